// DDPG: a deterministic actor and K critics, updated every step, exploring
// with Gaussian or Ornstein-Uhlenbeck noise.
#pragma once

#include "lnt/agents/actor_critic.hpp"
#include "lnt/agents/deterministic_actor.hpp"

namespace lnt {

// Exploration noise of DDPG.
enum class DdpgNoise {
  gaussian,           // Independent N(0, sigma) per step.
  ornstein_uhlenbeck, // Temporally correlated: x += theta (0 - x) dt + sigma sqrt(dt) N(0, 1).
};

std::string to_string(DdpgNoise noise);

// DDPG hyperparameters (defaults: the paper's continuous-control settings).
struct DdpgConfig {
  ActorCriticConfig base = [] {
    ActorCriticConfig b;
    b.hidden = {400, 300};
    b.actor_learning_rate = 1e-4;
    b.critic_learning_rate = 1e-3;
    b.tau = 1e-3;
    b.batch_size = 64;
    b.ensemble_size = 1;
    return b;
  }();                                          // Networks, learning rates, replay, ensemble.
  DdpgNoise noise = DdpgNoise::gaussian;        // Exploration noise.
  double noise_sigma = 0.1;                     // Its scale (unit action scale).
  double ou_theta = 0.15;                       // Ornstein-Uhlenbeck mean reversion.
  double ou_dt = 1e-2;                          // Ornstein-Uhlenbeck time step.
};

class DdpgAgent : public ActorCriticAgent {
 public:
  DdpgAgent(const DdpgConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
            std::string name);

 protected:
  torch::Tensor policy(const torch::Tensor& observations, bool explore) override;
  double learn(const ReplayBatch& batch) override;
  void save_algorithm(torch::serialize::OutputArchive& archive) const override;
  void load_algorithm(torch::serialize::InputArchive& archive) override;

 private:
  DdpgConfig ddpg_;
  DeterministicActor actor_;
  at::Generator generator_;
  torch::Tensor ou_state_;  // [1, act]
};

}  // namespace lnt
