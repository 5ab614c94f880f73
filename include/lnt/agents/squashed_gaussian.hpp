// SAC's tanh-squashed Gaussian over raw rows, forward and backward: from the
// actor's outputs (means, then pre-activations of the log std) and standard
// normal noise, the actions a = tanh(mean + std * noise) and their
// log-probabilities; back from dLoss/da and dLoss/dlog pi to dLoss/dOutputs,
// term by term as autograd differentiates SacAgent's tensor formulas.
// Preallocated: no allocation once grown to the batch.
#pragma once

#include <cstdint>
#include <vector>

namespace lnt {

// log std = min + (max - min) * (tanh(pre) + 1) / 2: SAC's bounds.
inline constexpr double kSacLogStdMin = -5.0, kSacLogStdMax = 2.0;

class SquashedGaussian {
 public:
  explicit SquashedGaussian(int64_t action_size) : a_(action_size) {}

  // outputs [n, 2A] (means, then log-std pre-activations), noise [n, A]; fills action() and log_prob().
  void sample(const float* outputs, const float* noise, int64_t n);
  const float* action() const { return action_.data(); }      // [n, A]
  const float* log_prob() const { return log_prob_.data(); }  // [n]

  // dLoss/dOutputs [n, 2A] of the last sample(), from dLoss/da [n, A] and dLoss/dlog pi per row [n].
  void backward(const float* action_grad, const float* log_prob_grad, float* output_grad) const;

 private:
  int64_t a_, n_ = 0;
  std::vector<float> action_, log_prob_;
  std::vector<float> u_, std_, z_, noise_, pre_tanh_;    // [n, A]: what backward() reads
  std::vector<float> mean_, pre_, term_;                 // [n, A]: scratch of sample()
  mutable std::vector<float> spread_, grad_a_, grad_b_;  // [n, A]: scratch of backward()
};

}  // namespace lnt
