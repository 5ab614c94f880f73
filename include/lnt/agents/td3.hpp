// TD3: a deterministic actor updated every `policy_delay` critic steps, target
// policy smoothing with clipped noise, and the minimum of K critics as target.
#pragma once

#include "lnt/agents/actor_critic.hpp"
#include "lnt/agents/deterministic_actor.hpp"

namespace lnt {

// TD3 hyperparameters (defaults: Fujimoto et al. 2018 with 256-256 networks).
struct Td3Config {
  ActorCriticConfig base;
  double exploration_noise = 0.1;
  double target_noise = 0.2;
  double noise_clip = 0.5;
  int64_t policy_delay = 2;

  void fields(FieldVisitor& v) {
    base.fields(v);
    v.number("exploration_noise", exploration_noise, {0.0, 10.0},
             "Std of the Gaussian added to actions while training (unit action scale).");
    v.number("target_noise", target_noise, {0.0, 10.0}, "Std of the smoothing noise on target actions.");
    v.number("noise_clip", noise_clip, {0.0, 10.0}, "Bound of that smoothing noise.");
    v.integer("policy_delay", policy_delay, {1, 1000}, "Critic steps per actor and target step.");
  }
  double discount() const { return base.replay.gamma; }
};

class Td3Agent : public ActorCriticAgent {
 public:
  Td3Agent(const Td3Config& config, const Space& observation_space, const Space& action_space, uint64_t seed,
           std::string name);

  // The target and critic step at every update, the actor step (all K critics
  // evaluated, back to the actions only) every policy_delay updates.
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
  Td3Config td3_;
  DeterministicActor actor_;
  at::Generator generator_;
  int64_t critic_steps_ = 0;
  torch::Tensor act_noise_, target_noise_;         // Normal draws: [1, act] for acting, [M*B, act] for smoothing.
  std::vector<float> next_actions_, action_grad_;  // Scratch, [M*B, act].
};

}  // namespace lnt
