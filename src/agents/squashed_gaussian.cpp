// The squashed Gaussian's sample and its gradient, over raw rows: a gather of the
// actor's outputs, then flat loops that call glibc's vector maths (libmvec) where
// the build found it, 4, 8 or 16 values at a time.
#include "lnt/agents/squashed_gaussian.hpp"

#include <algorithm>
#include <cmath>

#ifdef LNT_HAVE_LIBMVEC
// The vector versions of these functions are in libmvec (glibc 2.35 and later for tanhf and
// log1pf). Declared so, GCC calls them in the loops below (with -fno-math-errno), as glibc's
// own headers declare them under -ffast-math.
extern "C" {
__attribute__((simd("notinbranch"))) float expf(float) noexcept;
__attribute__((simd("notinbranch"))) float tanhf(float) noexcept;
__attribute__((simd("notinbranch"))) float log1pf(float) noexcept;
}
#endif

namespace lnt {

namespace {
#define LNT_SQUASH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
constexpr float kHalfRange = static_cast<float>(0.5 * (kSacLogStdMax - kSacLogStdMin));

// Per value k of [0, count): from mean, the log std's pre-activation and the noise, the
// action, what backward() reads, and the value's term of its row's log-probability.
// softplus(x) = log(1 + e^x) with LibTorch's threshold (x above 20: x itself).
LNT_SQUASH_CLONES void squash_forward(int64_t count, const float* __restrict mean, const float* __restrict pre,
                                      const float* __restrict noise, float* __restrict action, float* __restrict u_out,
                                      float* __restrict std_out, float* __restrict z_out, float* __restrict t_out,
                                      float* __restrict term) {
  const float log_sqrt_two_pi = static_cast<float>(0.5 * std::log(2.0 * M_PI));
  const float log_two = static_cast<float>(std::log(2.0));
  for (int64_t k = 0; k < count; ++k) {
    const float t = tanhf(pre[k]);
    const float log_std = static_cast<float>(kSacLogStdMin) + kHalfRange * (t + 1.0f);
    const float std = expf(log_std);
    const float u = mean[k] + std * noise[k];
    const float z = (u - mean[k]) * expf(-log_std);
    const float gaussian = -0.5f * z * z - log_std - log_sqrt_two_pi;
    const float x = -2.0f * u;
    const float softplus = x > 20.0f ? x : log1pf(expf(x));
    const float squash = 2.0f * (log_two - u - softplus);  // log(1 - tanh(u)^2)
    term[k] = gaussian - squash;
    action[k] = tanhf(u);
    u_out[k] = u;
    std_out[k] = std;
    z_out[k] = z;
    t_out[k] = t;
  }
}

// dLoss/dmean and dLoss/d(pre-activation) per value, from dLoss/da and the row's dLoss/dlog pi
// spread over its values (gl).
LNT_SQUASH_CLONES void squash_backward(int64_t count, const float* __restrict action_grad, const float* __restrict gl,
                                       const float* __restrict action, const float* __restrict u_in,
                                       const float* __restrict std_in, const float* __restrict z_in,
                                       const float* __restrict noise, const float* __restrict t_in,
                                       float* __restrict mean_grad, float* __restrict pre_grad) {
  for (int64_t k = 0; k < count; ++k) {
    const float a = action[k], u = u_in[k], std = std_in[k], z = z_in[k], g = gl[k];
    const float inverse_std = 1.0f / std;
    // dLoss/du: through a = tanh(u), through the squash term, through z = (u - mean) / std
    const float x = -2.0f * u;
    const float e = expf(x);
    const float slope = x > 20.0f ? 1.0f : e / (e + 1.0f);  // softplus'(x)
    const float squash_slope = 2.0f * (-1.0f + 2.0f * slope);
    const float du = action_grad[k] * (1.0f - a * a) - g * squash_slope - g * z * inverse_std;
    mean_grad[k] = du + g * z * inverse_std;
    // dLoss/dlog std: through u = mean + std * noise, through z, and the -log std term
    const float dlog_std = du * noise[k] * std + g * z * z - g;
    const float t = t_in[k];
    pre_grad[k] = dlog_std * kHalfRange * (1.0f - t * t);
  }
}
}  // namespace

void SquashedGaussian::sample(const float* outputs, const float* noise, int64_t n) {
  n_ = n;
  const auto size = static_cast<size_t>(n * a_);
  if (action_.size() < size) {
    for (auto* v :
         {&action_, &u_, &std_, &z_, &noise_, &pre_tanh_, &mean_, &pre_, &term_, &spread_, &grad_a_, &grad_b_})
      v->resize(size);
    log_prob_.resize(static_cast<size_t>(n));
  }
  // the rows' means and pre-activations, each into a flat array
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < a_; ++j) {
      mean_[static_cast<size_t>(i * a_ + j)] = outputs[i * 2 * a_ + j];
      pre_[static_cast<size_t>(i * a_ + j)] = outputs[i * 2 * a_ + a_ + j];
    }
  std::copy_n(noise, n * a_, noise_.data());
  squash_forward(n * a_, mean_.data(), pre_.data(), noise_.data(), action_.data(), u_.data(), std_.data(), z_.data(),
                 pre_tanh_.data(), term_.data());
  for (int64_t i = 0; i < n; ++i) {
    float log_prob = 0.0f;
    for (int64_t j = 0; j < a_; ++j) log_prob += term_[static_cast<size_t>(i * a_ + j)];
    log_prob_[static_cast<size_t>(i)] = log_prob;
  }
}

void SquashedGaussian::backward(const float* action_grad, const float* log_prob_grad, float* output_grad) const {
  for (int64_t i = 0; i < n_; ++i)
    for (int64_t j = 0; j < a_; ++j) spread_[static_cast<size_t>(i * a_ + j)] = log_prob_grad[i];
  squash_backward(n_ * a_, action_grad, spread_.data(), action_.data(), u_.data(), std_.data(), z_.data(),
                  noise_.data(), pre_tanh_.data(), grad_a_.data(), grad_b_.data());
  for (int64_t i = 0; i < n_; ++i)
    for (int64_t j = 0; j < a_; ++j) {
      output_grad[i * 2 * a_ + j] = grad_a_[static_cast<size_t>(i * a_ + j)];
      output_grad[i * 2 * a_ + a_ + j] = grad_b_[static_cast<size_t>(i * a_ + j)];
    }
}

}  // namespace lnt
