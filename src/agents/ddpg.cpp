// DDPG, read top to bottom: noisy policy, critic target, critic step, actor
// step, target averaging.
#include "lnt/agents/ddpg.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

namespace lnt {

DdpgAgent::DdpgAgent(const DdpgConfig& config, const Space& observation_space, const Space& action_space,
                     uint64_t seed, std::string name)
    : ActorCriticAgent(config.base, observation_space, action_space, seed, std::move(name)),
      ddpg_(config),
      actor_(observation_size_, action_size_, config.base.hidden, config.base.actor_learning_rate, seed + 2),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed + 3)),
      ou_state_(torch::zeros({1, action_size_})) {}

torch::Tensor DdpgAgent::policy(const torch::Tensor& observations, bool explore) {
  torch::Tensor a = actor_.forward(observations);
  if (!explore) return a;
  const torch::Tensor white = at::normal(0.0, 1.0, a.sizes(), generator_);
  if (ddpg_.noise == DdpgNoise::gaussian) return (a + ddpg_.noise_sigma * white).clamp(-1.0, 1.0);
  ou_state_ = ou_state_ - ddpg_.ou_theta * ou_state_ * ddpg_.ou_dt + ddpg_.noise_sigma * std::sqrt(ddpg_.ou_dt) * white;
  return (a + ou_state_).clamp(-1.0, 1.0);
}

double DdpgAgent::update_flops() const {
  const double m = static_cast<double>(actor_batches());
  return pass_flops(4.0, 3.0 * m + 3.0, action_size_);
}

double DdpgAgent::learn(const ReplayBatch& batch) {
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor next_obs = flat(batch.next_observations);
    target = batch.rewards +
             config_.replay.gamma * (1.0f - batch.terminals) * target_minimum(next_obs, actor_.forward_target(next_obs));
  }
  const double critic_loss = step_critics(batch, target);

  const torch::Tensor obs = flat(batch.observations);
  actor_.step(-critic_values_for_actor(obs, actor_.forward(obs)).mean());
  soft_update(*actor_.target, *actor_.online);
  soft_update(*target_critics_, *critics_);
  return critic_loss;
}

void DdpgAgent::save_algorithm(torch::serialize::OutputArchive& archive) const {
  actor_.save(archive);
  archive.write("generator", generator_.get_state());
  archive.write("ou_state", ou_state_);
}

void DdpgAgent::load_algorithm(torch::serialize::InputArchive& archive) {
  actor_.load(archive);
  torch::Tensor generator;
  archive.read("generator", generator);
  archive.read("ou_state", ou_state_);
  generator_.set_state(generator);
}

}  // namespace lnt
