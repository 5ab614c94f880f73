// A deterministic policy a = tanh(mlp(s)) with its target copy and optimiser:
// the actor TD3 and DDPG share.
#pragma once

#include <memory>

#include <torch/torch.h>

#include "lnt/agents/ensemble_mlp.hpp"

namespace lnt {

class DeterministicActor {
 public:
  DeterministicActor(int64_t observation_size, int64_t action_size, const std::vector<int64_t>& hidden,
                     double learning_rate, uint64_t seed);

  // Actions in [-1, 1] for observations [N, obs]: [N, act].
  torch::Tensor forward(const torch::Tensor& observations) { return torch::tanh(online->forward(observations).squeeze(0)); }
  torch::Tensor forward_target(const torch::Tensor& observations) {
    return torch::tanh(target->forward(observations).squeeze(0));
  }
  // One gradient step on `loss`.
  void step(const torch::Tensor& loss);

  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

  EnsembleMlp online;
  EnsembleMlp target;
  std::unique_ptr<torch::optim::Adam> optimizer;
};

}  // namespace lnt
