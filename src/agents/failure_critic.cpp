// The failure critic's storage, minibatches, target and update.
#include "lnt/agents/failure_critic.hpp"

#include <algorithm>
#include <cmath>

#include "lnt/agents/actor_critic.hpp"
#include "lnt/agents/archive.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

void FailureCriticConfig::fields(FieldVisitor& v) {
  v.number("gamma", gamma, {0.0, 1.0, true, true}, "gamma_fail: discount of the failure probability (0.5-0.95).");
  v.integer("ensemble_size", ensemble_size, {1, 64}, "K failure heads (one batched network).");
  v.integer_list("hidden", hidden, {1, 8192}, "Hidden layer widths of each head.");
  v.number("learning_rate", learning_rate, {0.0, 1.0, true}, "Adam step size.");
  v.number("tau", tau, {0.0, 1.0, true}, "Polyak factor of the target heads.");
  v.integer("batch_size", batch_size, {1, 1 << 20}, "Transitions per update.");
  v.integer("buffer_size", buffer_size, {1, int64_t{1} << 32}, "Transitions kept, of both agents.");
  v.integer("failure_buffer_size", failure_buffer_size, {1, int64_t{1} << 32},
            "Failure transitions (cost > 0) kept apart for oversampling.");
  v.number("failure_fraction", failure_fraction, {0.0, 1.0, false, false},
           "Share of each minibatch drawn from the failure transitions, once there are any.");
  v.integer("learning_starts", learning_starts, {0}, "Transitions stored before the first update.");
  v.integer("train_every", train_every, {1}, "Stored transitions between updates.");
}

FailureCritic::FailureCritic(const FailureCriticConfig& config, const Space& observation_space,
                             const Space& action_space, uint64_t seed)
    : config_(config),
      observation_space_(observation_space),
      action_space_(action_space),
      observation_size_(observation_space.flat_size()),
      stored_action_size_(action_space.flat_size()),
      encoded_action_size_(action_space.is_discrete() ? action_space.n : action_space.flat_size()),
      rng_(seed),
      all_(checked_replay_capacity(config.buffer_size, observation_size_, stored_action_size_, "failure"),
           observation_size_, stored_action_size_),
      failures_(checked_replay_capacity(config.failure_buffer_size, observation_size_, stored_action_size_, "failure"),
                observation_size_, stored_action_size_),
      heads_(nullptr),
      target_heads_(nullptr) {
  if (!action_space.is_discrete()) {
    std::vector<float> scale(action_space.low.size());
    for (size_t i = 0; i < scale.size(); ++i) scale[i] = 0.5f * (action_space.high[i] - action_space.low[i]);
    action_low_ = torch::tensor(action_space.low);
    action_scale_ = torch::tensor(scale);
  }
  const EnsembleMlpOptions shape{config.ensemble_size, observation_size_ + encoded_action_size_, 1, config.hidden,
                                 seed + 1};
  heads_ = EnsembleMlp(shape);
  target_heads_ = EnsembleMlp(shape);
  target_heads_->copy_parameters_from(*heads_);
  for (auto& p : target_heads_->parameters()) p.set_requires_grad(false);
  optimizer_ =
      std::make_unique<torch::optim::Adam>(heads_->parameters(), torch::optim::AdamOptions(config.learning_rate));
  input_ = torch::zeros({1, observation_size_ + encoded_action_size_});
  next_actions_ = torch::zeros({config.batch_size, stored_action_size_});
}

torch::Tensor FailureCritic::encode(const torch::Tensor& actions) const {
  if (action_space_.is_discrete())
    return torch::one_hot(actions.squeeze(-1).to(torch::kLong).clamp(0, action_space_.n - 1), action_space_.n)
        .to(torch::kFloat);
  return ((actions - action_low_) / action_scale_ - 1.0).clamp(-1.0, 1.0);
}

void FailureCritic::observe(std::span<const float> observation, const Action& action, double cost,
                            std::span<const float> next_observation, bool terminal) {
  const double c = std::clamp(cost, 0.0, 1.0);
  all_.add(observation, action, c, next_observation, terminal);
  if (c > 0.0) failures_.add(observation, action, c, next_observation, terminal);
  ++observed_;
}

ReplayBatch FailureCritic::sample() {
  const int64_t from_failures =
      failures_.size() > 0 ? static_cast<int64_t>(std::lround(config_.failure_fraction * config_.batch_size)) : 0;
  const int64_t from_all = config_.batch_size - from_failures;
  if (from_failures == 0) return all_.sample(rng_, 1, config_.batch_size, false);
  if (from_all == 0) return failures_.sample(rng_, 1, config_.batch_size, false);
  const ReplayBatch a = all_.sample(rng_, 1, from_all, false), f = failures_.sample(rng_, 1, from_failures, false);
  return {torch::cat({a.observations, f.observations}, 1), torch::cat({a.actions, f.actions}, 1),
          torch::cat({a.rewards, f.rewards}, 1), torch::cat({a.next_observations, f.next_observations}, 1),
          torch::cat({a.terminals, f.terminals}, 1)};
}

double FailureCritic::prior_logit() {
  static const double prior = std::log(0.01 / 0.99);
  return prior;
}

torch::Tensor FailureCritic::logits(EnsembleMlp& heads, const torch::Tensor& inputs) {
  return heads->forward(inputs) + prior_logit();
}

torch::Tensor FailureCritic::target(const torch::Tensor& costs, const torch::Tensor& terminals,
                                    const torch::Tensor& next_values, double gamma) {
  const torch::Tensor worst = std::get<0>(next_values.max(0));  // [B]: the most fearful head
  return costs + (1.0 - costs) * gamma * (1.0 - terminals) * worst;
}

UpdateStats FailureCritic::update(const PolicyActions& forward_policy) {
  UpdateStats stats;
  if (all_.size() < std::max(config_.learning_starts, int64_t{1}) || observed_ % config_.train_every != 0) return stats;
  const ReplayBatch batch = sample();  // [1, B, ...]
  const torch::Tensor observations = batch.observations[0], next_observations = batch.next_observations[0];
  const torch::Tensor costs = batch.rewards[0], terminals = batch.terminals[0];
  const int64_t k = config_.ensemble_size;
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor next_actions = encode(forward_policy(next_observations));
    const torch::Tensor next_inputs = torch::cat({next_observations, next_actions}, -1);  // [B, in]
    torch::Tensor next_logits = torch::empty({k, next_inputs.size(0)});
    // head by head, in ranges another thread may take: a head's numbers do not depend on the range
    for_ranges(work_, k, [&](int64_t first, int64_t count) {
      torch::NoGradGuard no_grad_here;  // grad mode is per thread
      next_logits.narrow(0, first, count)
          .copy_(target_heads_->forward_members(next_inputs, first, count, WeightGrad::none).squeeze(-1));
    });
    const torch::Tensor next_values = torch::sigmoid(next_logits + prior_logit());
    y = target(costs, terminals, next_values, config_.gamma).unsqueeze(0).expand({k, -1});
  }
  optimizer_->zero_grad();
  heads_->define_weight_grads();
  const torch::Tensor inputs = torch::cat({observations, encode(batch.actions[0])}, -1);  // [B, in]
  torch::Tensor loss = torch::empty({k});
  // each head's loss its own mean over the batch, its gradient its own, so that no head's step depends on K
  for_ranges(work_, k, [&](int64_t first, int64_t count) {
    torch::AutoGradMode grad_mode(true);
    const torch::Tensor predicted =
        heads_->forward_members(inputs, first, count, WeightGrad::accumulate).squeeze(-1) + prior_logit();
    const torch::Tensor range_loss =
        torch::binary_cross_entropy_with_logits(predicted, y.narrow(0, first, count), {}, {}, at::Reduction::None)
            .mean(1);
    range_loss.sum().backward();
    loss.narrow(0, first, count).copy_(range_loss.detach());
  });
  optimizer_->step();
  polyak_average(*target_heads_, *heads_, config_.tau);
  stats.loss = loss.mean().item<double>();
  stats.updated = true;
  ++updates_;
  if (!std::isfinite(stats.loss))
    throw NumericalError("failure critic: the loss is not finite at update " + std::to_string(updates_) +
                         " (try a smaller failure.learning_rate)");
  return stats;
}

double FailureCritic::update_flops() const {
  return 4.0 * static_cast<double>(config_.batch_size * config_.ensemble_size) *
         mlp_flops(observation_size_ + encoded_action_size_, config_.hidden, 1);
}

UpdateStats FailureCritic::update(Agent& forward_agent) {
  return update([this, &forward_agent](const torch::Tensor& next_observations) {
    const torch::Tensor x = next_observations.contiguous();
    best_actions(forward_agent, action_space_, {x.data_ptr<float>(), static_cast<size_t>(x.numel())},
                 {next_actions_.data_ptr<float>(), static_cast<size_t>(next_actions_.numel())});
    return next_actions_;
  });
}

void FailureCritic::values(std::span<const float> observation, const Action& action, std::span<float> out) {
  torch::NoGradGuard no_grad;
  float* x = input_.data_ptr<float>();
  std::copy(observation.begin(), observation.end(), x);
  float* a = x + observation_size_;
  if (action_space_.is_discrete()) {
    std::fill(a, a + encoded_action_size_, 0.0f);
    a[std::clamp<int64_t>(action.index, 0, action_space_.n - 1)] = 1.0f;
  } else {
    const float* low = action_low_.data_ptr<float>();
    const float* scale = action_scale_.data_ptr<float>();
    for (int64_t i = 0; i < encoded_action_size_; ++i)
      a[i] = std::clamp((action.values[i] - low[i]) / scale[i] - 1.0f, -1.0f, 1.0f);
  }
  const torch::Tensor p = torch::sigmoid(logits(heads_, input_)).reshape({-1});  // [K]
  std::copy(p.data_ptr<float>(), p.data_ptr<float>() + config_.ensemble_size, out.begin());
}

template <class Self, class Archive>
void FailureCritic::checkpoint_parts(Self& self, Archive& a) {
  a.part("heads", *self.heads_);
  a.part("target_heads", *self.target_heads_);
  a.part("optimizer", *self.optimizer_);
  a.part("all", self.all_);
  a.part("failures", self.failures_);
  a.rng("rng", self.rng_);
  a.counters("counters", self.observed_, self.updates_);
}

void FailureCritic::save(torch::serialize::OutputArchive& out) const {
  archive::Writer writer(out);
  checkpoint_parts(*this, writer);
}

void FailureCritic::load(torch::serialize::InputArchive& in) {
  archive::Reader reader(in);
  checkpoint_parts(*this, reader);
}

void FailureCritic::save(const std::string& path) const {
  archive::save_to_file(path, [this](archive::Writer& a) { checkpoint_parts(*this, a); });
}

void FailureCritic::load(const std::string& path) {
  archive::load_from_file(path, [this](archive::Reader& a) { checkpoint_parts(*this, a); });
}

}  // namespace lnt
