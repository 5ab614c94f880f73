// Forward and backward passes through members of an EnsembleMlp, written by
// hand over preallocated memory: one sgemm per member and layer, no autograd
// graph, no allocation once the workspace has grown to the batch. The updates'
// hot path runs here; LibTorch keeps the parameters, their gradients and their
// serialisation. Tests check both passes against LibTorch's autograd.
#pragma once

#include <cstdint>
#include <vector>

#include "lnt/agents/ensemble_mlp.hpp"

namespace lnt {

class EnsemblePass {
 public:
  // Passes through `net`'s parameters, read in place at every pass (the net must outlive this).
  explicit EnsemblePass(EnsembleMlpImpl& net);

  // Before the passes of one batch, on one thread: `rows` rows per member. Grows the
  // workspace when the batch is larger than any before (the only allocation).
  void prepare(int64_t rows);
  int64_t rows() const { return rows_; }
  int64_t members() const { return members_; }
  int64_t inputs() const { return width_.front(); }

  // Members [first, first + count), each on its own rows: member m reads
  // [rows, inputs] at input + m * input_stride (stride 0: one batch for all members)
  // and writes [rows, outputs] to output(m). Disjoint member ranges may run on
  // different threads at once. The input must stay alive until backward() with weight grads.
  void forward(const float* input, int64_t input_stride, int64_t first, int64_t count);
  const float* output(int64_t member) const { return outputs_.data() + member * rows_ * width_.back(); }
  // Where the caller writes dLoss/dOutput of member m ([rows, outputs]) before backward().
  float* output_grad(int64_t member) { return output_grads_.data() + member * rows_ * width_.back(); }

  // Back from output_grad() through the last forward() of members [first, first + count):
  // with `weight_grads`, the weights' and biases' gradients are added into their .grad()
  // (which must be defined); with `input_grad`, member m's dLoss/dInput [rows, inputs] is
  // written (not added) at input_grad + (m - first) * input_grad_stride.
  void backward(int64_t first, int64_t count, bool weight_grads, float* input_grad = nullptr,
                int64_t input_grad_stride = 0);

 private:
  // Throws unless [first, first + count) are members.
  void check_members(int64_t first, int64_t count, const char* pass) const;

  EnsembleMlpImpl& net_;
  std::vector<int64_t> width_;  // inputs, hidden..., outputs
  int64_t widest_ = 1;          // The widest hidden layer.
  int64_t members_;
  int64_t rows_ = 0, capacity_ = 0;
  std::vector<std::vector<float>> hidden_;  // [K, rows, width] after each hidden layer's ReLU
  std::vector<float> outputs_, output_grads_;
  std::vector<float> grad_a_, grad_b_;  // [K, rows, widest hidden]: gradients ping-ponged back
  std::vector<const float*> inputs_;    // Each member's input rows, from forward().
};

}  // namespace lnt
