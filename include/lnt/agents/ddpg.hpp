// DDPG: a deterministic actor and K critics, updated every step, exploring
// with Gaussian or Ornstein-Uhlenbeck noise.
#pragma once

#include "lnt/agents/actor_critic.hpp"
#include "lnt/agents/deterministic_actor.hpp"

namespace lnt {

// Exploration noise of DDPG.
enum class DdpgNoise {
  gaussian,            // Independent N(0, sigma) per step.
  ornstein_uhlenbeck,  // Temporally correlated: x += theta (0 - x) dt + sigma sqrt(dt) N(0, 1).
};

inline const Choices<DdpgNoise> kDdpgNoises{{"gaussian", DdpgNoise::gaussian},
                                            {"ornstein_uhlenbeck", DdpgNoise::ornstein_uhlenbeck}};
inline std::string to_string(DdpgNoise noise) { return name_of(kDdpgNoises, noise); }

// DDPG hyperparameters (defaults: the paper's continuous-control settings).
struct DdpgConfig {
  ActorCriticConfig base{.hidden = {400, 300},
                         .actor_learning_rate = 1e-4,
                         .critic_learning_rate = 1e-3,
                         .tau = 1e-3,
                         .replay = {.batch_size = 64, .ensemble_size = 1}};
  DdpgNoise noise = DdpgNoise::gaussian;
  double noise_sigma = 0.1;
  double ou_theta = 0.15;
  double ou_dt = 1e-2;

  void fields(FieldVisitor& v) {
    base.fields(v);
    v.choice("noise", noise, kDdpgNoises,
             "Exploration noise: gaussian, or ornstein_uhlenbeck (temporally correlated).");
    v.number("noise_sigma", noise_sigma, {0.0, 10.0}, "Scale of the exploration noise (unit action scale).");
    v.number("ou_theta", ou_theta, {0.0, 1e3}, "Ornstein-Uhlenbeck mean reversion.");
    v.number("ou_dt", ou_dt, {0.0, 1.0, true}, "Ornstein-Uhlenbeck time step.");
  }
  double discount() const { return base.replay.gamma; }
};

class DdpgAgent : public ActorCriticAgent {
 public:
  DdpgAgent(const DdpgConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
            std::string name);

  // The target, the critic step and the actor step through all K critics (back to the actions only).
  double update_flops() const override;

 protected:
  torch::Tensor policy(const torch::Tensor& observations, bool explore) override;
  void act_unit(const float* observation, bool explore, float* unit) override;  // By hand.
  double learn(const ReplayBatch& batch) override;
  std::unique_ptr<ActorCriticAgent> unbuffered_twin(uint64_t seed) const override;
  const EnsembleMlpImpl& policy_network() const override { return *actor_.online; }
  void save_algorithm(archive::Writer& archive) const override;
  void load_algorithm(archive::Reader& archive) override;
  // The parts both of them name, once.
  template <class Self, class Archive>
  static void algorithm_parts(Self& self, Archive& archive);

 private:
  DdpgConfig ddpg_;
  DeterministicActor actor_;
  at::Generator generator_;
  torch::Tensor ou_state_;  // [1, act]
  torch::Tensor white_;     // [1, act] scratch: a standard normal draw for acting
};

}  // namespace lnt
