// Double DQN with a batched critic ensemble.
#include "lnt/agents/ddqn.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "lnt/agents/archive.hpp"
#include "lnt/agents/fused_adam.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/work_share.hpp"

namespace lnt {

DdqnAgent::DdqnAgent(const DdqnConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
                     std::string name)
    : config_(config),
      name_(std::move(name)),
      observation_space_(observation_space),
      action_space_(action_space),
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
  optimizer_ =
      std::make_unique<torch::optim::Adam>(online_->parameters(), torch::optim::AdamOptions(config.learning_rate));
  input_ = torch::zeros({1, observation_size_});
  online_pass_.emplace(*online_);
  target_pass_.emplace(*target_);
  act_pass_.emplace(*online_);
  target_act_pass_.emplace(*target_);
  member_losses_.assign(static_cast<size_t>(config.replay.ensemble_size), 0.0);
  wanted_.assign(static_cast<size_t>(config.replay.ensemble_size * config.replay.batch_size), 0.0f);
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
  // greedy on the ensemble mean (by hand: one pass of every member on this row)
  const EnsemblePass& q = values_at(observation);
  int64_t best = 0;
  float best_mean = 0.0f;
  for (int64_t a = 0; a < num_actions_; ++a) {
    float sum = 0.0f;
    for (int64_t m = 0; m < q.members(); ++m) sum += q.output(m)[a];
    const float mean = sum / static_cast<float>(q.members());
    if (a == 0 || mean > best_mean) {  // the first of the highest, as argmax
      best = a;
      best_mean = mean;
    }
  }
  action.index = best;
}

const EnsemblePass& DdqnAgent::values_at(std::span<const float> observation) {
  EnsemblePass& q = *act_pass_;
  q.prepare(1);
  q.forward(observation.data(), 0, 0, q.members());
  return q;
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

void DdqnAgent::q_values(std::span<const float> observation, const Action& action, std::span<float> values) {
  const EnsemblePass& q = values_at(observation);
  for (size_t m = 0; m < values.size(); ++m) values[m] = q.output(static_cast<int64_t>(m))[action.index];
}

void DdqnAgent::target_q_values(std::span<const float> observation, const Action& action, std::span<float> values) {
  EnsemblePass& q = *target_act_pass_;
  q.prepare(1);
  q.forward(observation.data(), 0, 0, q.members());
  for (size_t m = 0; m < values.size(); ++m) values[m] = q.output(static_cast<int64_t>(m))[action.index];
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

  buffer_.sample_into(rng_, config_.replay.ensemble_size, config_.replay.batch_size,
                      config_.replay.ensemble_batches == EnsembleBatches::independent, batch_);
  const double loss = learn(batch_);
  ++updates_;

  stats.updated = true;
  stats.loss = loss / static_cast<double>(config_.replay.ensemble_size);
  if (!std::isfinite(stats.loss))
    throw NumericalError(name_ + " agent: the critic loss is not finite at update " + std::to_string(updates_) +
                         " (try a smaller learning rate)");
  if (updates_ % config_.target_update_period == 0) target_->copy_parameters_from(*online_);
  return stats;
}

double DdqnAgent::learn(const ReplayBatch& batch) {
  const int64_t k = config_.replay.ensemble_size, b = config_.replay.batch_size, obs = observation_size_,
                actions = num_actions_;
  const torch::Tensor observations = batch.observations.contiguous(), next = batch.next_observations.contiguous();
  const torch::Tensor rewards = batch.rewards.contiguous(), terminals = batch.terminals.contiguous(),
                      taken = batch.actions.contiguous();  // [K, B, 1], the action index as a float
  const float* r = rewards.data_ptr<float>();
  const float* d = terminals.data_ptr<float>();
  const float* a_taken = taken.data_ptr<float>();
  const float gamma = static_cast<float>(config_.replay.gamma);
  online_->define_weight_grads();
  zero_gradients(*optimizer_);
  EnsemblePass& online = *online_pass_;
  EnsemblePass& target = *target_pass_;
  online.prepare(b);
  target.prepare(b);
  // member by member, all by hand: the double DQN target (a' picked by the online net, valued by
  // the target net), then the Huber loss (mean over the batch) and its gradient; members' sum
  for_ranges(work_, k, [&](int64_t first, int64_t count) {
    online.forward(next.data_ptr<float>(), b * obs, first, count);
    target.forward(next.data_ptr<float>(), b * obs, first, count);
    for (int64_t m = first; m < first + count; ++m)
      for (int64_t i = 0; i < b; ++i) {
        const float* q = online.output(m) + i * actions;
        const int64_t best = std::max_element(q, q + actions) - q;  // the first of the highest, as argmax
        const int64_t j = m * b + i;
        wanted_[static_cast<size_t>(j)] = r[j] + gamma * (1.0f - d[j]) * target.output(m)[i * actions + best];
      }
    online.forward(observations.data_ptr<float>(), b * obs, first, count);
    for (int64_t m = first; m < first + count; ++m) {
      float* grad = online.output_grad(m);
      std::fill_n(grad, b * actions, 0.0f);
      double loss = 0.0;
      for (int64_t i = 0; i < b; ++i) {
        const auto a = static_cast<int64_t>(a_taken[m * b + i]);
        const float error = online.output(m)[i * actions + a] - wanted_[static_cast<size_t>(m * b + i)];
        const float size = std::abs(error);
        loss += size < 1.0f ? 0.5 * static_cast<double>(error) * error : static_cast<double>(size) - 0.5;
        grad[i * actions + a] = (size < 1.0f ? error : (error > 0.0f ? 1.0f : -1.0f)) / static_cast<float>(b);
      }
      member_losses_[static_cast<size_t>(m)] = loss / static_cast<double>(b);
    }
    online.backward(first, count, /*weight_grads=*/true);
  });
  fused_adam_step(*optimizer_);
  double loss = 0.0;
  for (double l : member_losses_) loss += l;
  return loss;
}

template <class Self, class Archive>
void DdqnAgent::checkpoint_parts(Self& self, Archive& a) {
  a.part("online", *self.online_);
  a.part("target", *self.target_);
  a.part("optimizer", *self.optimizer_);
  a.part("buffer", self.buffer_);
  a.rng("rng", self.rng_);
  a.counters("counters", self.explore_steps_, self.observed_, self.updates_);
}

void DdqnAgent::save(const std::string& path) const {
  archive::save_to_file(path, [this](archive::Writer& a) { checkpoint_parts(*this, a); });
}

void DdqnAgent::load(const std::string& path) {
  archive::load_from_file(path, [this](archive::Reader& a) { checkpoint_parts(*this, a); });
}

std::optional<AgentNetworks> DdqnAgent::networks() const {
  AgentNetworks n{observation_space_, action_space_, online_->dense(), online_->dense()};
  return n;
}

bool DdqnAgent::load_networks(const std::string& path) {
  archive::load_from_file(path, [this](archive::Reader& a) { a.part("online", *online_); });
  return true;
}

}  // namespace lnt
