// Soft Actor-Critic, read top to bottom: policy, critic target, critic step,
// actor step, temperature step, target averaging.
#include "lnt/agents/sac.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include "lnt/agents/archive.hpp"

#include <cmath>

namespace lnt {

namespace {
constexpr double kLogStdMin = -5.0, kLogStdMax = 2.0;
}

torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std) {
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = -0.5 * z.pow(2) - log_std - 0.5 * std::log(2.0 * M_PI);
  // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))
  const torch::Tensor squash = 2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u));
  return (gaussian - squash).sum(-1);
}

SacAgent::SacAgent(const SacConfig& config, const Space& observation_space, const Space& action_space,
                   uint64_t seed, std::string name)
    : ActorCriticAgent(config.base, observation_space, action_space, seed, std::move(name)),
      sac_(config),
      target_entropy_(is_set(config.target_entropy) ? config.target_entropy : -static_cast<double>(action_size_)),
      actor_(EnsembleMlpOptions{1, observation_size_, 2 * action_size_, config.base.hidden, seed + 2}),
      generator_(at::make_generator<at::CPUGeneratorImpl>(seed + 3)) {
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
  const torch::Tensor log_std =
      kLogStdMin + 0.5 * (kLogStdMax - kLogStdMin) * (torch::tanh(out.narrow(-1, action_size_, action_size_)) + 1.0);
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

double SacAgent::learn(const ReplayBatch& batch) {
  const torch::Tensor alpha = log_alpha_.exp().detach();

  // critic target: r + gamma (1 - d) (min_k Q'_k(s', a') - alpha log pi(a'|s')),
  // the entropy term only with backup_entropy
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor next_obs = flat(batch.next_observations);
    const Sample next = sample(next_obs);
    torch::Tensor soft = target_minimum(next_obs, next.action);
    if (sac_.backup_entropy) {
      const torch::Tensor entropy = (alpha * next.log_prob);
      soft = soft - (config_.replay.ensemble_batches == EnsembleBatches::shared
                         ? entropy.unsqueeze(0).expand_as(soft)
                         : entropy.view_as(soft));
    }
    target = batch.rewards + config_.replay.gamma * (1.0f - batch.terminals) * soft;
  }
  const double critic_loss = step_critics(batch, target);

  // actor: maximise min_k Q_k(s, a) - alpha log pi(a|s), a reparameterised
  const torch::Tensor obs = flat(batch.observations);
  const Sample now = sample(obs);
  const torch::Tensor q = std::get<0>(critic_values_for_actor(obs, now.action).min(0));
  const torch::Tensor actor_loss = (alpha * now.log_prob - q).mean();
  actor_optimizer_->zero_grad();
  actor_loss.backward();
  actor_optimizer_->step();

  // temperature: keep the policy's entropy near the target
  if (sac_.autotune) {
    const torch::Tensor alpha_loss = -(log_alpha_ * (now.log_prob.detach() + target_entropy_)).mean();
    alpha_optimizer_->zero_grad();
    alpha_loss.backward();
    alpha_optimizer_->step();
  }

  soft_update(*target_critics_, *critics_);
  return critic_loss;
}

void SacAgent::save_algorithm(torch::serialize::OutputArchive& out) const {
  archive::write(out, "actor", *actor_);
  archive::write(out, "actor_optimizer", *actor_optimizer_);
  archive::write(out, "alpha_optimizer", *alpha_optimizer_);
  out.write("log_alpha", log_alpha_.detach());
  out.write("generator", generator_.get_state());
}

void SacAgent::load_algorithm(torch::serialize::InputArchive& in) {
  archive::read(in, "actor", *actor_);
  archive::read(in, "actor_optimizer", *actor_optimizer_);
  archive::read(in, "alpha_optimizer", *alpha_optimizer_);
  torch::Tensor log_alpha, generator;
  in.read("log_alpha", log_alpha);
  in.read("generator", generator);
  {
    torch::NoGradGuard no_grad;
    log_alpha_.copy_(log_alpha);
  }
  generator_.set_state(generator);
}

}  // namespace lnt
