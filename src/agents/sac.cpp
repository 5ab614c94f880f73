// Soft Actor-Critic, read top to bottom: policy, the policy's samples, critic
// target, critic step, actor step beside target averaging, temperature step.
#include "lnt/agents/sac.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include "lnt/agents/archive.hpp"
#include "lnt/agents/fused_adam.hpp"

#include <cmath>

namespace lnt {

torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std) {
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = -0.5 * z.pow(2) - log_std - 0.5 * std::log(2.0 * M_PI);
  // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))
  const torch::Tensor squash = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  return (gaussian - squash).sum(-1);
}

SacAgent::SacAgent(const SacConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
                   std::string name)
    : ActorCriticAgent(config.base, observation_space, action_space, seed, std::move(name)),
      sac_(config),
      target_entropy_(is_set(config.target_entropy) ? config.target_entropy : -static_cast<double>(action_size_)),
      actor_(EnsembleMlpOptions{1, observation_size_, 2 * action_size_, config.base.hidden, seed + 2}),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed + 3)),
      next_sample_(action_size_),
      now_sample_(action_size_),
      act_sample_(action_size_) {
  actor_pass_.emplace(*actor_);
  next_pass_.emplace(*actor_);
  act_pass_.emplace(*actor_);
  act_noise_ = torch::empty({1, action_size_});
  actor_optimizer_ = std::make_unique<torch::optim::Adam>(actor_->parameters(),
                                                          torch::optim::AdamOptions(config.base.actor_learning_rate));
  log_alpha_ = torch::full({1}, std::log(config.initial_alpha), torch::requires_grad());
  alpha_optimizer_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha_},
                                                          torch::optim::AdamOptions(config.alpha_learning_rate));
}

std::pair<torch::Tensor, torch::Tensor> SacAgent::gaussian(const torch::Tensor& observations) {
  const torch::Tensor out = actor_->forward(observations).squeeze(0);  // [N, 2 act]
  const torch::Tensor mean = out.narrow(-1, 0, action_size_);
  // log std squashed smoothly into [min, max]
  const torch::Tensor log_std = kSacLogStdMin + 0.5 * (kSacLogStdMax - kSacLogStdMin) *
                                                    (torch::tanh(out.narrow(-1, action_size_, action_size_)) + 1.0);
  return {mean, log_std};
}

SacAgent::Sample SacAgent::sample(const torch::Tensor& observations) {
  const auto [mean, log_std] = gaussian(observations);
  const torch::Tensor noise = at::normal(0.0, 1.0, mean.sizes(), generator_);
  const torch::Tensor u = mean + log_std.exp() * noise;
  return {torch::tanh(u), squashed_gaussian_log_prob(u, mean, log_std)};
}

double SacAgent::update_flops() const {
  const double m = static_cast<double>(actor_batches());
  return pass_flops(4.0, 3.0 * m + 3.0, 2 * action_size_);
}

torch::Tensor SacAgent::policy(const torch::Tensor& observations, bool explore) {
  if (explore) return sample(observations).action;
  return torch::tanh(gaussian(observations).first);  // the deployed policy: the mode
}

void SacAgent::act_unit(const float* observation, bool explore, float* unit) {
  EnsemblePass& actor = *act_pass_;
  actor.prepare(1);
  actor.forward(observation, 0, 0, 1);
  const float* out = actor.output(0);
  if (!explore) {  // the deployed policy: the mode
    for (int64_t j = 0; j < action_size_; ++j) unit[j] = std::tanh(out[j]);
    return;
  }
  act_noise_.normal_(0.0, 1.0, generator_);  // the draw sample() makes
  act_sample_.sample(out, act_noise_.data_ptr<float>(), 1);
  std::copy_n(act_sample_.action(), action_size_, unit);
}

void SacAgent::draw_noise(torch::Tensor& noise, int64_t n) {
  if (noise.numel() != n * action_size_) noise = torch::empty({n, action_size_});
  noise.normal_(0.0, 1.0, generator_);  // the draw sample() makes
}

void SacAgent::sample_by_hand(EnsemblePass& pass, const torch::Tensor& observations, const torch::Tensor& noise,
                              SquashedGaussian& sample) {
  pass.forward(observations.data_ptr<float>(), 0, 0, 1);
  sample.sample(pass.output(0), noise.data_ptr<float>(), observations.size(0));
}

double SacAgent::learn(const ReplayBatch& batch) {
  const float alpha = std::exp(log_alpha_.item<float>());
  const torch::Tensor next_obs = flat(batch.next_observations).contiguous();
  const torch::Tensor obs = flat(batch.observations).contiguous();
  sample_policies(next_obs, obs);
  const double critic_loss = step_critics_to_soft_target(batch, next_obs, alpha);
  step_actor(obs, alpha);
  if (sac_.autotune) step_temperature(obs.size(0));
  return critic_loss;
}

void SacAgent::sample_policies(const torch::Tensor& next_obs, const torch::Tensor& obs) {
  // the policy's samples a' ~ pi(s') for the target and a ~ pi(s) for the actor's loss read no
  // critic: their noise is drawn first, in that order, and the two passes may run on two threads
  const int64_t next_n = next_obs.size(0), n = obs.size(0);
  draw_noise(next_noise_, next_n);
  draw_noise(noise_, n);
  next_pass_->prepare(next_n);
  actor_pass_->prepare(n);
  for_ranges(work_, 2, [&](int64_t first, int64_t count) {
    for (int64_t i = first; i < first + count; ++i) {
      if (i == 0)
        sample_by_hand(*next_pass_, next_obs, next_noise_, next_sample_);
      else
        sample_by_hand(*actor_pass_, obs, noise_, now_sample_);
    }
  });
}

double SacAgent::step_critics_to_soft_target(const ReplayBatch& batch, const torch::Tensor& next_obs, float alpha) {
  // the entropy term only with backup_entropy
  const int64_t next_n = next_obs.size(0);
  const float* lowest = lowest_target(next_obs.data_ptr<float>(), next_sample_.action(), next_n);
  soft_values_.resize(static_cast<size_t>(next_n));
  for (int64_t i = 0; i < next_n; ++i)
    soft_values_[static_cast<size_t>(i)] =
        lowest[i] - (sac_.backup_entropy ? alpha * next_sample_.log_prob()[i] : 0.0f);
  return step_critics(batch, bootstrap_target(batch, soft_values_.data()));
}

void SacAgent::step_actor(const torch::Tensor& obs, float alpha) {
  // maximise min_k Q_k(s, a) - alpha log pi(a|s), a reparameterised: the loss's
  // gradient by hand, back through the critics (to the actions), the squashing and the actor
  const int64_t k = config_.replay.ensemble_size, n = obs.size(0);
  EnsemblePass& actor = *actor_pass_;
  EnsemblePass& critics = critics_on_rows(obs.data_ptr<float>(), now_sample_.action(), n, k);
  const float share = 1.0f / static_cast<float>(n);  // the loss is a mean over the rows
  for (int64_t i = 0; i < n; ++i) {
    int64_t lowest = 0;  // the first critic of the lowest value takes the row's gradient, as min() gives it
    for (int64_t m = 1; m < k; ++m)
      if (critics.output(m)[i] < critics.output(lowest)[i]) lowest = m;
    for (int64_t m = 0; m < k; ++m) critics.output_grad(m)[i] = m == lowest ? -share : 0.0f;
  }
  const float* action_grad = actions_grad(k);
  log_prob_grad_.assign(static_cast<size_t>(n), alpha * share);
  now_sample_.backward(action_grad, log_prob_grad_.data(), actor.output_grad(0));
  actor_->define_weight_grads();
  // the actor's step and the critics' target averaging touch different parameters: two threads may run
  // them, piece 0 the actor's step and the others the average's pieces
  const int64_t averages = polyak_pieces(*critics_);
  for_ranges(work_, 1 + averages, [&](int64_t first, int64_t count) {
    for (int64_t i = first; i < first + count; ++i) {
      if (i == 0) {
        zero_gradients(*actor_optimizer_);
        actor.backward(0, 1, /*weight_grads=*/true);
        fused_adam_step(*actor_optimizer_);
      } else {
        polyak_average(*target_critics_, *critics_, config_.tau, i - 1, averages);
      }
    }
  });
}

void SacAgent::step_temperature(int64_t n) {
  // keep the policy's entropy near the target (loss -log alpha (log pi + H), mean over rows)
  double mean = 0.0;
  for (int64_t i = 0; i < n; ++i) mean += static_cast<double>(now_sample_.log_prob()[i]) + target_entropy_;
  if (!log_alpha_.grad().defined()) log_alpha_.mutable_grad() = torch::zeros_like(log_alpha_);
  log_alpha_.mutable_grad().fill_(-mean / static_cast<double>(n));
  fused_adam_step(*alpha_optimizer_);
}

template <class Self, class Archive>
void SacAgent::algorithm_parts(Self& self, Archive& a) {
  a.part("actor", *self.actor_);
  a.part("actor_optimizer", *self.actor_optimizer_);
  a.part("alpha_optimizer", *self.alpha_optimizer_);
  a.parameter("log_alpha", self.log_alpha_);
  a.generator("generator", self.generator_);
}

void SacAgent::save_algorithm(archive::Writer& archive) const { algorithm_parts(*this, archive); }
void SacAgent::load_algorithm(archive::Reader& archive) { algorithm_parts(*this, archive); }

std::unique_ptr<ActorCriticAgent> SacAgent::unbuffered_twin(uint64_t seed) const {
  SacConfig settings = sac_;
  settings.base.replay.buffer_size = 1;
  settings.base.replay.learning_starts = 1;
  return std::make_unique<SacAgent>(settings, observation_space_, action_space_, seed, name_);
}

}  // namespace lnt
