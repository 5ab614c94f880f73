// TD3, read top to bottom: policy with exploration noise, smoothed target,
// critic step, delayed actor and target steps.
#include "lnt/agents/td3.hpp"

#include <algorithm>

#include <ATen/CPUGeneratorImpl.h>

namespace lnt {

Td3Agent::Td3Agent(const Td3Config& config, const Space& observation_space, const Space& action_space, uint64_t seed,
                   std::string name)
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
  // the actor's step passes through the first critic alone
  const double k = static_cast<double>(config_.replay.ensemble_size);
  return pass_flops(1.0 + 3.0 / d, m + 3.0 + 2.0 * m / (d * k), action_size_);
}

void Td3Agent::act_unit(const float* observation, bool explore, float* unit) {
  actor_.act(observation, unit);
  if (!explore) return;
  if (!act_noise_.defined()) act_noise_ = torch::empty({1, action_size_});
  act_noise_.normal_(0.0, td3_.exploration_noise, generator_);  // the draw policy() makes
  const float* noise = act_noise_.data_ptr<float>();
  for (int64_t j = 0; j < action_size_; ++j) unit[j] = std::clamp(unit[j] + noise[j], -1.0f, 1.0f);
}

double Td3Agent::learn(const ReplayBatch& batch) {
  // critic target with target policy smoothing: a' = clip(pi'(s') + clip(noise, -c, c), -1, 1)
  const torch::Tensor next_obs = flat(batch.next_observations).contiguous();
  const int64_t n = next_obs.size(0);
  const float* next = actor_.actions(next_obs.data_ptr<float>(), n, /*of_target=*/true);
  if (target_noise_.numel() != n * action_size_) target_noise_ = torch::empty({n, action_size_});
  target_noise_.normal_(0.0, td3_.target_noise, generator_);
  const float* noise = target_noise_.data_ptr<float>();
  const auto clip = static_cast<float>(td3_.noise_clip);
  next_actions_.resize(static_cast<size_t>(n * action_size_));
  for (int64_t i = 0; i < n * action_size_; ++i)
    next_actions_[static_cast<size_t>(i)] = std::clamp(next[i] + std::clamp(noise[i], -clip, clip), -1.0f, 1.0f);
  const float* lowest = lowest_target(next_obs.data_ptr<float>(), next_actions_.data(), n);
  const double critic_loss = step_critics(batch, bootstrap_target(batch, lowest));

  // every policy_delay steps: the actor up the first critic (loss -mean Q_0(s, pi(s))), then all targets
  if (++critic_steps_ % td3_.policy_delay == 0) {
    const torch::Tensor obs = flat(batch.observations).contiguous();
    EnsemblePass& critics =
        critics_on_rows(obs.data_ptr<float>(), actor_.actions(obs.data_ptr<float>(), n, false), n, /*members=*/1);
    std::fill_n(critics.output_grad(0), n, -1.0f / static_cast<float>(n));
    actor_.step(actions_grad(1));
    soft_update(*actor_.target, *actor_.online);
    soft_update(*target_critics_, *critics_);
  }
  return critic_loss;
}

template <class Self, class Archive>
void Td3Agent::algorithm_parts(Self& self, Archive& a) {
  a.parts_of(self.actor_);
  a.generator("generator", self.generator_);
  a.count("critic_steps", self.critic_steps_);
}

void Td3Agent::save_algorithm(archive::Writer& archive) const { algorithm_parts(*this, archive); }
void Td3Agent::load_algorithm(archive::Reader& archive) { algorithm_parts(*this, archive); }

std::unique_ptr<ActorCriticAgent> Td3Agent::unbuffered_twin(uint64_t seed) const {
  Td3Config settings = td3_;
  settings.base.replay.buffer_size = 1;
  settings.base.replay.learning_starts = 1;
  return std::make_unique<Td3Agent>(settings, observation_space_, action_space_, seed, name_);
}

}  // namespace lnt
