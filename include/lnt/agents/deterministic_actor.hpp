// A deterministic policy a = tanh(mlp(s)) with its target copy and optimiser:
// the actor TD3 and DDPG share. The updates' and acting's passes are written
// by hand (EnsemblePass); the tensor forward() serves act_batch and tests.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include <torch/torch.h>

#include "lnt/agents/archive.hpp"
#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/ensemble_pass.hpp"

namespace lnt {

class DeterministicActor {
 public:
  DeterministicActor(int64_t observation_size, int64_t action_size, const std::vector<int64_t>& hidden,
                     double learning_rate, uint64_t seed);

  // Actions in [-1, 1] for observations [N, obs]: [N, act].
  torch::Tensor forward(const torch::Tensor& observations) {
    return torch::tanh(online->forward(observations).squeeze(0));
  }
  torch::Tensor forward_target(const torch::Tensor& observations) {
    return torch::tanh(target->forward(observations).squeeze(0));
  }
  // By hand: the online (or target) actor's actions at n observations [n, obs]: [n, act],
  // valid until the next call. The online one's pass is kept for step().
  const float* actions(const float* observations, int64_t n, bool of_target);
  // One gradient step from dLoss/da [n, act] at the last online actions().
  void step(const float* action_grad);
  // The online actor's action for one observation, into `unit` (acting; its own workspace).
  void act(const float* observation, float* unit);

  // Its parts, into (out of) the archive of the agent that holds it.
  void save(archive::Writer& archive) const;
  void load(archive::Reader& archive);

  EnsembleMlp online;
  EnsembleMlp target;
  std::unique_ptr<torch::optim::Adam> optimizer;

 private:
  int64_t action_size_;
  std::optional<EnsemblePass> online_pass_, target_pass_, act_pass_;
  std::vector<float> online_actions_, target_actions_;
};

}  // namespace lnt
