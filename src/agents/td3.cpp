// TD3, read top to bottom: policy with exploration noise, smoothed target,
// critic step, delayed actor and target steps.
#include "lnt/agents/td3.hpp"

#include <ATen/CPUGeneratorImpl.h>

namespace lnt {

Td3Agent::Td3Agent(const Td3Config& config, const Space& observation_space, const Space& action_space,
                   uint64_t seed, std::string name)
    : ActorCriticAgent(config.base, observation_space, action_space, seed, std::move(name)),
      td3_(config),
      actor_(observation_size_, action_size_, config.base.hidden, config.base.actor_learning_rate, seed + 2),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed + 3)) {}

torch::Tensor Td3Agent::policy(const torch::Tensor& observations, bool explore) {
  torch::Tensor a = actor_.forward(observations);
  if (explore) a = (a + at::normal(0.0, td3_.exploration_noise, a.sizes(), generator_)).clamp(-1.0, 1.0);
  return a;
}

double Td3Agent::update_flops() const {
  const double m = static_cast<double>(actor_batches()), d = static_cast<double>(td3_.policy_delay);
  return pass_flops(1.0 + 3.0 / d, m + 3.0 + 2.0 * m / d, action_size_);
}

double Td3Agent::learn(const ReplayBatch& batch) {
  // critic target with target policy smoothing
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor next_obs = flat(batch.next_observations);
    torch::Tensor next = actor_.forward_target(next_obs);
    const torch::Tensor noise =
        at::normal(0.0, td3_.target_noise, next.sizes(), generator_).clamp(-td3_.noise_clip, td3_.noise_clip);
    next = (next + noise).clamp(-1.0, 1.0);
    target = batch.rewards + config_.replay.gamma * (1.0f - batch.terminals) * target_minimum(next_obs, next);
  }
  const double critic_loss = step_critics(batch, target);

  // every policy_delay steps: actor on the first critic, then all targets
  if (++critic_steps_ % td3_.policy_delay == 0) {
    const torch::Tensor obs = flat(batch.observations);
    const torch::Tensor q = critic_values_for_actor(obs, actor_.forward(obs))[0];
    actor_.step(-q.mean());
    soft_update(*actor_.target, *actor_.online);
    soft_update(*target_critics_, *critics_);
  }
  return critic_loss;
}

void Td3Agent::save_algorithm(torch::serialize::OutputArchive& archive) const {
  actor_.save(archive);
  archive.write("generator", generator_.get_state());
  archive.write("critic_steps", torch::tensor(critic_steps_));
}

void Td3Agent::load_algorithm(torch::serialize::InputArchive& archive) {
  actor_.load(archive);
  torch::Tensor generator, steps;
  archive.read("generator", generator);
  archive.read("critic_steps", steps);
  generator_.set_state(generator);
  critic_steps_ = steps.item<int64_t>();
}

}  // namespace lnt
