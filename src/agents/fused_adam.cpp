// Adam, one loop per parameter tensor, or per piece of them that two threads share.
#include "lnt/agents/fused_adam.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "element_pieces.hpp"

namespace lnt {

namespace {
// One parameter tensor's step, vectorised for AVX-512 or AVX2 where the CPU has it (chosen when the program loads).
__attribute__((target_clones("avx512f", "avx2", "default"))) void adam_update(float* w, const float* g, float* m,
                                                                              float* v, int64_t n, float b1, float b2,
                                                                              float one_minus_b1, float one_minus_b2,
                                                                              float root_correction2, float eps,
                                                                              float step_size) {
  for (int64_t i = 0; i < n; ++i) {
    m[i] = m[i] * b1 + one_minus_b1 * g[i];
    v[i] = v[i] * b2 + one_minus_b2 * g[i] * g[i];
    w[i] -= step_size * m[i] / (std::sqrt(v[i]) / root_correction2 + eps);
  }
}
// The optimiser's key for a parameter's state, LibTorch's own (the address of its TensorImpl as
// text), remembered per address: making it anew takes a string stream at every step.
const std::string& state_key(const torch::Tensor& p) {
  thread_local std::unordered_map<const void*, std::string> keys;
  const void* impl = p.unsafeGetTensorImpl();
  auto [it, added] = keys.try_emplace(impl);
  if (added) it->second = c10::guts::to_string(impl);
  return it->second;
}
}  // namespace

void fused_adam_step(torch::optim::Adam& optimizer, WorkShare* work) {
  torch::NoGradGuard no_grad;
  // one parameter tensor's memory and the constants of its step
  struct Span {
    float *w, *m, *v;
    const float* g;
    int64_t n;
    float b1, b2, one_minus_b1, one_minus_b2, root_correction2, eps, step_size;
  };
  thread_local std::vector<Span> this_threads_spans;  // kept between steps: no allocation once grown
  std::vector<Span>* spans = &this_threads_spans;     // the ranges below may run on another thread
  spans->clear();
  int64_t total = 0;
  for (auto& group : optimizer.param_groups()) {
    const auto& options = static_cast<const torch::optim::AdamOptions&>(group.options());
    if (options.weight_decay() != 0.0 || options.amsgrad())
      throw std::invalid_argument("fused_adam_step: weight decay and amsgrad are not supported");
    const double beta1 = std::get<0>(options.betas()), beta2 = std::get<1>(options.betas());
    for (auto& p : group.params()) {
      if (!p.grad().defined()) continue;
      auto& slot = optimizer.state()[state_key(p)];
      if (!slot) {  // as LibTorch's Adam creates it at a parameter's first step
        auto state = std::make_unique<torch::optim::AdamParamState>();
        state->step(0);
        state->exp_avg(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        state->exp_avg_sq(torch::zeros_like(p, torch::MemoryFormat::Preserve));
        slot = std::move(state);
      }
      auto& state = static_cast<torch::optim::AdamParamState&>(*slot);
      state.step(state.step() + 1);
      const double correction1 = 1.0 - std::pow(beta1, static_cast<double>(state.step()));
      const double correction2 = 1.0 - std::pow(beta2, static_cast<double>(state.step()));
      if (!p.is_contiguous() || !p.grad().is_contiguous())
        throw std::logic_error("fused_adam_step: parameters and gradients must be contiguous");
      spans->push_back({p.data_ptr<float>(), state.exp_avg().data_ptr<float>(), state.exp_avg_sq().data_ptr<float>(),
                        p.grad().data_ptr<float>(), p.numel(), static_cast<float>(beta1), static_cast<float>(beta2),
                        static_cast<float>(1.0 - beta1), static_cast<float>(1.0 - beta2),
                        static_cast<float>(std::sqrt(correction2)), static_cast<float>(options.eps()),
                        static_cast<float>(options.lr() / correction1)});
      total += p.numel();
    }
  }
  // elementwise: the same bits however the pieces fall on the threads
  const int64_t pieces = work ? element_pieces(total) : 1;
  for_ranges(work, pieces, [spans, total, pieces](int64_t first, int64_t count) {
    for (int64_t piece = first; piece < first + count; ++piece)
      for_piece_spans(
          spans->size(), [spans](size_t i) { return (*spans)[i].n; }, total, piece, pieces,
          [spans](size_t i, int64_t begin, int64_t end) {
            const Span& s = (*spans)[i];
            adam_update(s.w + begin, s.g + begin, s.m + begin, s.v + begin, end - begin, s.b1, s.b2, s.one_minus_b1,
                        s.one_minus_b2, s.root_correction2, s.eps, s.step_size);
          });
  });
}

void zero_gradients(torch::optim::Optimizer& optimizer) {
  for (auto& group : optimizer.param_groups())
    for (auto& p : group.params())
      if (p.grad().defined()) std::fill_n(p.grad().data_ptr<float>(), p.grad().numel(), 0.0f);
}

}  // namespace lnt
