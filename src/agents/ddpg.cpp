// DDPG, read top to bottom: noisy policy, critic target, critic step, actor
// step, target averaging.
#include "lnt/agents/ddpg.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>

namespace lnt {

DdpgAgent::DdpgAgent(const DdpgConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
                     std::string name)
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

void DdpgAgent::act_unit(const float* observation, bool explore, float* unit) {
  actor_.act(observation, unit);
  if (!explore) return;
  if (!white_.defined()) white_ = torch::empty({1, action_size_});
  white_.normal_(0.0, 1.0, generator_);  // the draw policy() makes
  const float* white = white_.data_ptr<float>();
  const auto sigma = static_cast<float>(ddpg_.noise_sigma);
  float* ou = ou_state_.data_ptr<float>();
  for (int64_t j = 0; j < action_size_; ++j) {
    float noise = sigma * white[j];
    if (ddpg_.noise == DdpgNoise::ornstein_uhlenbeck) {
      ou[j] = ou[j] - static_cast<float>(ddpg_.ou_theta) * ou[j] * static_cast<float>(ddpg_.ou_dt) +
              static_cast<float>(ddpg_.noise_sigma * std::sqrt(ddpg_.ou_dt)) * white[j];
      noise = ou[j];
    }
    unit[j] = std::clamp(unit[j] + noise, -1.0f, 1.0f);
  }
}

double DdpgAgent::learn(const ReplayBatch& batch) {
  const torch::Tensor next_obs = flat(batch.next_observations).contiguous();
  const int64_t n = next_obs.size(0);
  const float* lowest =
      lowest_target(next_obs.data_ptr<float>(), actor_.actions(next_obs.data_ptr<float>(), n, /*of_target=*/true), n);
  const double critic_loss = step_critics(batch, bootstrap_target(batch, lowest));

  // the actor up every critic: loss -mean_k,i Q_k(s_i, pi(s_i))
  const torch::Tensor obs = flat(batch.observations).contiguous();
  const int64_t k = config_.replay.ensemble_size;
  EnsemblePass& critics = critics_on_rows(obs.data_ptr<float>(), actor_.actions(obs.data_ptr<float>(), n, false), n, k);
  for (int64_t m = 0; m < k; ++m) std::fill_n(critics.output_grad(m), n, -1.0f / static_cast<float>(k * n));
  actor_.step(actions_grad(k));
  soft_update(*actor_.target, *actor_.online);
  soft_update(*target_critics_, *critics_);
  return critic_loss;
}

template <class Self, class Archive>
void DdpgAgent::algorithm_parts(Self& self, Archive& a) {
  a.parts_of(self.actor_);
  a.generator("generator", self.generator_);
  a.tensor("ou_state", self.ou_state_);
}

void DdpgAgent::save_algorithm(archive::Writer& archive) const { algorithm_parts(*this, archive); }
void DdpgAgent::load_algorithm(archive::Reader& archive) { algorithm_parts(*this, archive); }

std::unique_ptr<ActorCriticAgent> DdpgAgent::unbuffered_twin(uint64_t seed) const {
  DdpgConfig settings = ddpg_;
  settings.base.replay.buffer_size = 1;
  settings.base.replay.learning_starts = 1;
  return std::make_unique<DdpgAgent>(settings, observation_space_, action_space_, seed, name_);
}

}  // namespace lnt
