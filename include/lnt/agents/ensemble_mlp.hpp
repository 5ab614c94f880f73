// A batched ensemble of K multilayer perceptrons: weights stacked as
// [K, in, out] and evaluated with one batched matrix product per layer, so K
// critics cost one network call. Members never share parameters or gradients.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "lnt/core/agent_networks.hpp"

namespace lnt {

// Shape of an ensemble MLP.
struct EnsembleMlpOptions {
  int64_t members = 1;          // K, the number of independent networks.
  int64_t inputs = 1;           // Input width.
  int64_t outputs = 1;          // Output width.
  std::vector<int64_t> hidden;  // Hidden layer widths (ReLU after each).
  uint64_t seed = 0;            // Seed of the initial weights.
};

// What a pass through some members of an ensemble does with their weights.
enum class WeightGrad {
  none,        // No gradient reaches the weights (the inputs may still carry one).
  accumulate,  // Gradients add into the weights' .grad() (which must be defined):
               // passes through disjoint members may run on different threads at once.
};

// FLOPs of one forward pass of one sample through an MLP of these widths:
// two per multiply-add.
double mlp_flops(int64_t inputs, const std::vector<int64_t>& hidden, int64_t outputs);

class EnsembleMlpImpl : public torch::nn::Module {
 public:
  explicit EnsembleMlpImpl(const EnsembleMlpOptions& options);

  // x: [K, B, inputs] (each member its own batch) or [B, inputs] (one batch
  // for all members). Returns [K, B, outputs].
  torch::Tensor forward(const torch::Tensor& x);
  // Members [first, first + count) alone: x is [count, B, inputs] or [B, inputs];
  // returns [count, B, outputs], member by member the numbers forward() gives.
  torch::Tensor forward_members(const torch::Tensor& x, int64_t first, int64_t count, WeightGrad grad);
  int64_t members() const { return options_.members; }
  // Define every parameter's .grad() (zeros where undefined), as
  // WeightGrad::accumulate needs before passes run on several threads.
  void define_weight_grads();

  // Copy all parameters from another ensemble of the same shape.
  void copy_parameters_from(const EnsembleMlpImpl& other);

  // The layers' parameters, for the passes written by hand (EnsemblePass):
  // weights [K, in, out] and biases [K, 1, out], contiguous floats.
  const std::vector<torch::Tensor>& layer_weights() const { return weights_; }
  const std::vector<torch::Tensor>& layer_biases() const { return biases_; }
  const EnsembleMlpOptions& options() const { return options_; }
  // The parameters as plain numbers, keeping the first `outputs` outputs of the last
  // layer (all of them when < 1).
  DenseEnsemble dense(int64_t outputs = 0) const;

 private:
  EnsembleMlpOptions options_;
  std::vector<torch::Tensor> weights_;  // [K, in, out] per layer.
  std::vector<torch::Tensor> biases_;   // [K, 1, out] per layer.
};
TORCH_MODULE(EnsembleMlp);

}  // namespace lnt
