// Batched ensemble MLP.
#include "lnt/agents/ensemble_mlp.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lnt {

EnsembleMlpImpl::EnsembleMlpImpl(const EnsembleMlpOptions& options) : options_(options) {
  if (options.members < 1 || options.inputs < 1 || options.outputs < 1)
    throw std::invalid_argument("EnsembleMlp: members, inputs and outputs must be >= 1");
  auto generator = at::make_generator<at::CPUGeneratorImpl>(options.seed);
  std::vector<int64_t> widths{options.inputs};
  widths.insert(widths.end(), options.hidden.begin(), options.hidden.end());
  widths.push_back(options.outputs);
  torch::NoGradGuard no_grad;
  for (size_t l = 0; l + 1 < widths.size(); ++l) {
    // the default initialisation of torch::nn::Linear, drawn per member
    const double bound = 1.0 / std::sqrt(static_cast<double>(widths[l]));
    auto w = torch::empty({options.members, widths[l], widths[l + 1]}).uniform_(-bound, bound, generator);
    auto b = torch::empty({options.members, 1, widths[l + 1]}).uniform_(-bound, bound, generator);
    // "w0", "b0", ...: appended, not "w" + ...: GCC 12 warns (wrongly) of an overflow in that operator+
    const std::string layer = std::to_string(l);
    weights_.push_back(register_parameter(std::string("w").append(layer), w));
    biases_.push_back(register_parameter(std::string("b").append(layer), b));
  }
}

torch::Tensor EnsembleMlpImpl::forward(const torch::Tensor& x) {
  torch::Tensor h = x.dim() == 2 ? x.unsqueeze(0).expand({options_.members, x.size(0), x.size(1)}) : x;
  for (size_t l = 0; l < weights_.size(); ++l) {
    h = torch::baddbmm(biases_[l], h, weights_[l]);
    if (l + 1 < weights_.size()) h = torch::relu(h);
  }
  return h;
}

namespace {
// Members [first, first + count) of a stacked parameter, as a tensor that shares its storage.
torch::Tensor member_view(const torch::Tensor& parameter, int64_t first, int64_t count, WeightGrad grad) {
  torch::Tensor view = parameter.detach().narrow(0, first, count);
  if (grad == WeightGrad::accumulate) {
    if (!parameter.grad().defined())
      throw std::logic_error("EnsembleMlp::forward_members: the weights' gradients must be defined");
    view.set_requires_grad(true);
    view.mutable_grad() = parameter.grad().narrow(0, first, count);  // backward adds into these members' slice
  }
  return view;
}
}  // namespace

void EnsembleMlpImpl::define_weight_grads() {
  // the layers' own lists, not parameters(): that builds a new list (names and all) at every call
  for (auto* layer : {&weights_, &biases_})
    for (auto& p : *layer)
      if (!p.grad().defined()) p.mutable_grad() = torch::zeros_like(p);
}

torch::Tensor EnsembleMlpImpl::forward_members(const torch::Tensor& x, int64_t first, int64_t count, WeightGrad grad) {
  if (first < 0 || count < 1 || first + count > options_.members)
    throw std::invalid_argument("EnsembleMlp::forward_members: members out of range");
  torch::Tensor h = x.dim() == 2 ? x.unsqueeze(0).expand({count, x.size(0), x.size(1)}) : x;
  for (size_t l = 0; l < weights_.size(); ++l) {
    h = torch::baddbmm(member_view(biases_[l], first, count, grad), h, member_view(weights_[l], first, count, grad));
    if (l + 1 < weights_.size()) h = torch::relu(h);
  }
  return h;
}

void EnsembleMlpImpl::copy_parameters_from(const EnsembleMlpImpl& other) {
  torch::NoGradGuard no_grad;
  auto mine = parameters();
  auto theirs = other.parameters();
  if (mine.size() != theirs.size()) throw std::invalid_argument("EnsembleMlp: shapes differ");
  for (size_t i = 0; i < mine.size(); ++i) mine[i].copy_(theirs[i]);
}

DenseEnsemble EnsembleMlpImpl::dense(int64_t outputs) const {
  DenseEnsemble d;
  d.members = options_.members;
  d.widths = {options_.inputs};
  d.widths.insert(d.widths.end(), options_.hidden.begin(), options_.hidden.end());
  const int64_t kept = outputs > 0 ? std::min(outputs, options_.outputs) : options_.outputs;
  d.widths.push_back(kept);
  for (size_t l = 0; l < weights_.size(); ++l) {
    const bool last = l + 1 == weights_.size();
    const torch::Tensor w = (last ? weights_[l].narrow(2, 0, kept) : weights_[l]).detach().contiguous();
    const torch::Tensor b = (last ? biases_[l].narrow(2, 0, kept) : biases_[l]).detach().contiguous();
    d.weights.emplace_back(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
    d.biases.emplace_back(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
  }
  return d;
}

double mlp_flops(int64_t inputs, const std::vector<int64_t>& hidden, int64_t outputs) {
  double flops = 0.0;
  int64_t width = inputs;
  for (int64_t h : hidden) {
    flops += 2.0 * static_cast<double>(width * h);
    width = h;
  }
  return flops + 2.0 * static_cast<double>(width * outputs);
}

}  // namespace lnt
