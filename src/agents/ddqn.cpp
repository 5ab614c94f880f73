// Double DQN with a batched critic ensemble.
#include "lnt/agents/ddqn.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lnt/agents/archive.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

DdqnAgent::DdqnAgent(const DdqnConfig& config, const Space& observation_space,
                     const Space& action_space, uint64_t seed, std::string name)
    : config_(config),
      name_(std::move(name)),
      observation_size_(observation_space.flat_size()),
      num_actions_(action_space.n),
      online_(nullptr),
      target_(nullptr),
      buffer_(checked_replay_capacity(config.replay.buffer_size, observation_space.flat_size(), 1, name_),
              observation_space.flat_size(), 1),
      rng_(seed) {
  if (!action_space.is_discrete())
    throw ConfigError(name_ + ".algo = \"ddqn\" needs a discrete action space; this environment's actions are " +
                      action_space.describe());
  EnsembleMlpOptions net{config.replay.ensemble_size, observation_size_, num_actions_, config.hidden, seed};
  online_ = EnsembleMlp(net);
  target_ = EnsembleMlp(net);
  target_->copy_parameters_from(*online_);
  for (auto& p : target_->parameters()) p.set_requires_grad(false);
  optimizer_ = std::make_unique<torch::optim::Adam>(online_->parameters(),
                                                    torch::optim::AdamOptions(config.learning_rate));
  input_ = torch::zeros({1, observation_size_});
}

double DdqnAgent::epsilon() const {
  if (config_.epsilon_decay_steps <= 0) return config_.epsilon_end;
  const double f = std::min(1.0, static_cast<double>(explore_steps_) / config_.epsilon_decay_steps);
  return config_.epsilon_start + f * (config_.epsilon_end - config_.epsilon_start);
}

torch::Tensor DdqnAgent::observation_tensor(std::span<const float> observation) {
  std::copy(observation.begin(), observation.end(), input_.data_ptr<float>());
  return input_;
}

torch::Tensor DdqnAgent::all_q_values(std::span<const float> observation) {
  torch::NoGradGuard no_grad;
  return online_->forward(observation_tensor(observation)).squeeze(1);  // [K, A]
}

void DdqnAgent::act(std::span<const float> observation, bool explore, Action& action) {
  if (explore) {
    const double eps = epsilon();
    ++explore_steps_;
    if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < eps) {
      action.index = std::uniform_int_distribution<int64_t>(0, num_actions_ - 1)(rng_);
      return;
    }
  }
  // greedy on the ensemble mean
  action.index = all_q_values(observation).mean(0).argmax().item<int64_t>();
}

bool DdqnAgent::act_batch(std::span<const float> observations, std::span<float> actions) {
  const auto n = static_cast<int64_t>(actions.size());
  torch::NoGradGuard no_grad;
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(observations.data()), {n, observation_size_}, torch::kFloat);
  // greedy on the ensemble mean, as act() without exploration
  const torch::Tensor best = online_->forward(x).mean(0).argmax(-1).to(torch::kFloat).contiguous();  // [n]
  std::copy_n(best.data_ptr<float>(), n, actions.begin());
  return true;
}

void DdqnAgent::q_values(std::span<const float> observation, const Action& action,
                         std::span<float> values) {
  torch::Tensor q = all_q_values(observation).select(1, action.index).contiguous();
  std::copy_n(q.data_ptr<float>(), values.size(), values.begin());
}

void DdqnAgent::observe(const Transition& t) {
  buffer_.add(t.observation, t.action, t.reward, t.next_observation, t.terminal);
  ++observed_;
}

double DdqnAgent::update_flops() const {
  return 5.0 * static_cast<double>(config_.replay.ensemble_size * config_.replay.batch_size) *
         mlp_flops(observation_size_, config_.hidden, num_actions_);
}

UpdateStats DdqnAgent::update() {
  UpdateStats stats;
  if (buffer_.size() < std::max(config_.replay.learning_starts, int64_t{1}) ||
      observed_ % config_.replay.train_every != 0)
    return stats;

  const ReplayBatch batch = buffer_.sample(rng_, config_.replay.ensemble_size, config_.replay.batch_size,
                                           config_.replay.ensemble_batches == EnsembleBatches::independent);
  // double DQN target: each member picks a' with its online net, values it with its target net
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    torch::Tensor next_action = online_->forward(batch.next_observations).argmax(2, /*keepdim=*/true);
    torch::Tensor next_q = target_->forward(batch.next_observations).gather(2, next_action).squeeze(2);
    target = batch.rewards + config_.replay.gamma * (1.0f - batch.terminals) * next_q;
  }
  torch::Tensor taken = batch.actions.to(torch::kLong);  // [K, B, 1]
  torch::Tensor q = online_->forward(batch.observations).gather(2, taken).squeeze(2);
  // mean over the batch, sum over members: each member's gradient is its own loss's
  torch::Tensor per_member = torch::smooth_l1_loss(q, target, at::Reduction::None).mean(1);
  torch::Tensor loss = per_member.sum();

  optimizer_->zero_grad();
  loss.backward();
  optimizer_->step();
  ++updates_;

  stats.updated = true;
  stats.loss = loss.item<double>() / static_cast<double>(config_.replay.ensemble_size);
  if (!std::isfinite(stats.loss))
    throw NumericalError(name_ + " agent: the critic loss is not finite at update " +
                         std::to_string(updates_) + " (try a smaller learning rate)");
  if (updates_ % config_.target_update_period == 0) target_->copy_parameters_from(*online_);
  return stats;
}

void DdqnAgent::save(const std::string& path) const {
  torch::serialize::OutputArchive out;
  archive::write(out, "online", *online_);
  archive::write(out, "target", *target_);
  archive::write(out, "optimizer", *optimizer_);
  archive::write(out, "buffer", buffer_);
  archive::write_rng(out, "rng", rng_);
  archive::write_counters(out, "counters", {explore_steps_, observed_, updates_});
  archive::save_file(out, path);
}

void DdqnAgent::load(const std::string& path) {
  torch::serialize::InputArchive in;
  in.load_from(path);
  archive::read(in, "online", *online_);
  archive::read(in, "target", *target_);
  archive::read(in, "optimizer", *optimizer_);
  archive::read(in, "buffer", buffer_);
  archive::read_rng(in, "rng", rng_);
  archive::read_counters(in, "counters", {&explore_steps_, &observed_, &updates_});
}

}  // namespace lnt
