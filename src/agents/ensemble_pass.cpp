// Hand-written passes through an ensemble MLP: sgemm per member and layer.
#include "lnt/agents/ensemble_pass.hpp"

#include <cblas.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace lnt {

// The elementwise loops, vectorised for AVX-512 or AVX2 where the CPU has it (chosen when the program loads).
namespace {
#define LNT_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))

// out + bias in every row, in one pass over out (the product went in with beta 0)
LNT_VECTOR_CLONES void add_bias(float* out, const float* bias, int64_t rows, int64_t width) {
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t j = 0; j < width; ++j) out[r * width + j] = bias[j] + out[r * width + j];
}

// the same, then the ReLU, in the same pass
LNT_VECTOR_CLONES void add_bias_relu(float* out, const float* bias, int64_t rows, int64_t width) {
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t j = 0; j < width; ++j) {
      const float z = bias[j] + out[r * width + j];
      out[r * width + j] = z > 0.0f ? z : 0.0f;
    }
}

// grad where the ReLU's output was positive, 0 elsewhere
LNT_VECTOR_CLONES void relu_mask(float* grad, const float* output, int64_t n) {
  for (int64_t i = 0; i < n; ++i) grad[i] = output[i] > 0.0f ? grad[i] : 0.0f;
}

LNT_VECTOR_CLONES void add_column_sums(float* sums, const float* x, int64_t rows, int64_t width) {
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t j = 0; j < width; ++j) sums[j] += x[r * width + j];
}
}  // namespace

EnsemblePass::EnsemblePass(EnsembleMlpImpl& net) : net_(net), members_(net.members()) {
  const EnsembleMlpOptions& o = net.options();
  width_.push_back(o.inputs);
  width_.insert(width_.end(), o.hidden.begin(), o.hidden.end());
  width_.push_back(o.outputs);
  hidden_.resize(o.hidden.size());
  for (int64_t w : o.hidden) widest_ = std::max(widest_, w);
  inputs_.assign(static_cast<size_t>(members_), nullptr);
}

void EnsemblePass::check_members(int64_t first, int64_t count, const char* pass) const {
  if (first < 0 || count < 1 || first + count > members_)
    throw std::invalid_argument(std::string("EnsemblePass::") + pass + ": members out of range");
}

void EnsemblePass::prepare(int64_t rows) {
  if (rows < 1) throw std::invalid_argument("EnsemblePass: a batch needs at least one row");
  rows_ = rows;
  if (rows <= capacity_) return;
  capacity_ = rows;
  for (size_t l = 0; l < hidden_.size(); ++l) hidden_[l].resize(static_cast<size_t>(members_ * rows * width_[l + 1]));
  outputs_.resize(static_cast<size_t>(members_ * rows * width_.back()));
  output_grads_.resize(outputs_.size());
  grad_a_.resize(static_cast<size_t>(members_ * rows * widest_));
  grad_b_.resize(grad_a_.size());
}

void EnsemblePass::forward(const float* input, int64_t input_stride, int64_t first, int64_t count) {
  check_members(first, count, "forward");
  const auto& weights = net_.layer_weights();
  const auto& biases = net_.layer_biases();
  const auto layers = static_cast<int64_t>(weights.size());
  const int n = static_cast<int>(rows_);
  for (int64_t m = first; m < first + count; ++m) {
    const float* in = input + m * input_stride;
    inputs_[static_cast<size_t>(m)] = in;
    for (int64_t l = 0; l < layers; ++l) {
      const int64_t fan_in = width_[l], fan_out = width_[l + 1];
      float* out = l + 1 < layers ? hidden_[static_cast<size_t>(l)].data() + m * rows_ * fan_out
                                  : outputs_.data() + m * rows_ * fan_out;
      const float* w = weights[static_cast<size_t>(l)].data_ptr<float>() + m * fan_in * fan_out;
      const float* b = biases[static_cast<size_t>(l)].data_ptr<float>() + m * fan_out;
      cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, static_cast<int>(fan_out), static_cast<int>(fan_in),
                  1.0f, in, static_cast<int>(fan_in), w, static_cast<int>(fan_out), 0.0f, out,
                  static_cast<int>(fan_out));
      if (l + 1 < layers)
        add_bias_relu(out, b, rows_, fan_out);
      else
        add_bias(out, b, rows_, fan_out);
      in = out;
    }
  }
}

void EnsemblePass::backward(int64_t first, int64_t count, bool weight_grads, float* input_grad,
                            int64_t input_grad_stride) {
  check_members(first, count, "backward");
  const auto& weights = net_.layer_weights();
  const auto& biases = net_.layer_biases();
  const auto layers = static_cast<int64_t>(weights.size());
  const int n = static_cast<int>(rows_);
  for (int64_t m = first; m < first + count; ++m) {
    const float* grad = output_grads_.data() + m * rows_ * width_.back();  // dLoss/dZ of the layer at hand
    float* spare[2] = {grad_a_.data() + m * rows_ * widest_, grad_b_.data() + m * rows_ * widest_};
    for (int64_t l = layers - 1; l >= 0; --l) {
      const int64_t fan_in = width_[l], fan_out = width_[l + 1];
      const float* below =
          l > 0 ? hidden_[static_cast<size_t>(l - 1)].data() + m * rows_ * fan_in : inputs_[static_cast<size_t>(m)];
      const torch::Tensor& w_tensor = weights[static_cast<size_t>(l)];
      const float* w = w_tensor.data_ptr<float>() + m * fan_in * fan_out;
      if (weight_grads) {
        float* dw = w_tensor.grad().data_ptr<float>() + m * fan_in * fan_out;
        float* db = biases[static_cast<size_t>(l)].grad().data_ptr<float>() + m * fan_out;
        cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, static_cast<int>(fan_in), static_cast<int>(fan_out), n,
                    1.0f, below, static_cast<int>(fan_in), grad, static_cast<int>(fan_out), 1.0f, dw,
                    static_cast<int>(fan_out));
        add_column_sums(db, grad, rows_, fan_out);
      }
      if (l == 0 && !input_grad) break;
      float* down = l > 0 ? spare[l % 2] : input_grad + (m - first) * input_grad_stride;
      cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, n, static_cast<int>(fan_in), static_cast<int>(fan_out), 1.0f,
                  grad, static_cast<int>(fan_out), w, static_cast<int>(fan_out), 0.0f, down, static_cast<int>(fan_in));
      if (l > 0) relu_mask(down, below, rows_ * fan_in);  // through the ReLU below
      grad = down;
    }
  }
}

}  // namespace lnt
