// Shared machinery of the off-policy actor-critics.
#include "lnt/agents/actor_critic.hpp"

#include <algorithm>
#include <cmath>

#include "element_pieces.hpp"
#include "lnt/agents/archive.hpp"
#include "lnt/agents/fused_adam.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

ActorCriticAgent::ActorCriticAgent(const ActorCriticConfig& config, const Space& observation_space,
                                   const Space& action_space, uint64_t seed, std::string name)
    : config_(config),
      name_(std::move(name)),
      observation_space_(observation_space),
      action_space_(action_space),
      observation_size_(observation_space.flat_size()),
      action_size_(action_space.flat_size()),
      rng_(seed),
      critics_(nullptr),
      target_critics_(nullptr),
      buffer_(checked_replay_capacity(config.replay.buffer_size, observation_space.flat_size(),
                                      action_space.flat_size(), name_),
              observation_space.flat_size(), action_space.flat_size()) {
  if (action_space.is_discrete())
    throw ConfigError(name_ + ".algo needs a box action space; this environment's actions are " +
                      action_space.describe() + " (use algo = \"ddqn\")");
  action_low_ = torch::tensor(action_space.low);
  action_scale_ = torch::tensor(box_action_scale(action_space));

  EnsembleMlpOptions critic{config.replay.ensemble_size, observation_size_ + action_size_, 1, config.hidden, seed + 1};
  critics_ = EnsembleMlp(critic);
  target_critics_ = EnsembleMlp(critic);
  target_critics_->copy_parameters_from(*critics_);
  for (auto& p : target_critics_->parameters()) p.set_requires_grad(false);
  critic_optimizer_ = std::make_unique<torch::optim::Adam>(critics_->parameters(),
                                                           torch::optim::AdamOptions(config.critic_learning_rate));
  critic_pass_.emplace(*critics_);
  q_pass_.emplace(*critics_);
  q_row_.assign(static_cast<size_t>(observation_size_ + action_size_), 0.0f);
  target_pass_.emplace(*target_critics_);
  target_q_pass_.emplace(*target_critics_);
  member_losses_.assign(static_cast<size_t>(config.replay.ensemble_size), 0.0);
  input_ = torch::zeros({1, observation_size_});
  unit_action_.values.assign(static_cast<size_t>(action_size_), 0.0f);
}

void ActorCriticAgent::to_unit(std::span<const float> env_action, float* unit) const {
  const float* low = action_low_.data_ptr<float>();
  const float* scale = action_scale_.data_ptr<float>();
  for (int64_t i = 0; i < action_size_; ++i)
    unit[i] = std::clamp((env_action[i] - low[i]) / scale[i] - 1.0f, -1.0f, 1.0f);
}

bool ActorCriticAgent::warming_up() const {
  return acting_copy_ ? published_warming_up_ : buffer_.size() < config_.replay.learning_starts;
}

std::unique_ptr<Agent> ActorCriticAgent::acting_copy(uint64_t seed) const {
  std::unique_ptr<ActorCriticAgent> copy = unbuffered_twin(seed);
  copy->acting_copy_ = true;
  publish(*copy);
  return copy;
}

void ActorCriticAgent::publish(Agent& to) const {
  auto* copy = dynamic_cast<ActorCriticAgent*>(&to);
  if (!copy || !copy->acting_copy_) throw std::invalid_argument("ActorCriticAgent::publish: not an acting copy");
  copy->critics_->copy_parameters_from(*critics_);
  copy->target_critics_->copy_parameters_from(*target_critics_);
  // the copy is not const: its policy network is only reached through the const accessor
  const_cast<EnsembleMlpImpl&>(copy->policy_network()).copy_parameters_from(policy_network());
  copy->published_warming_up_ = warming_up();
}

void ActorCriticAgent::act(std::span<const float> observation, bool explore, Action& action) {
  float* unit = unit_action_.values.data();
  if (explore && warming_up()) {
    // warm-up: uniform random actions fill the buffer
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    for (int64_t i = 0; i < action_size_; ++i) unit[i] = uniform(rng_);
  } else {
    act_unit(observation.data(), explore, unit);
  }
  const float* low = action_low_.data_ptr<float>();
  const float* scale = action_scale_.data_ptr<float>();
  for (int64_t i = 0; i < action_size_; ++i) action.values[i] = low[i] + (unit[i] + 1.0f) * scale[i];
}

void ActorCriticAgent::act_unit(const float* observation, bool explore, float* unit) {
  torch::NoGradGuard no_grad;
  std::copy_n(observation, observation_size_, input_.data_ptr<float>());
  const torch::Tensor a = policy(input_, explore).contiguous();
  std::copy_n(a.data_ptr<float>(), action_size_, unit);
}

bool ActorCriticAgent::act_batch(std::span<const float> observations, std::span<float> actions) {
  const int64_t n = static_cast<int64_t>(actions.size()) / action_size_;
  torch::NoGradGuard no_grad;
  // a view of the caller's observations: the policy only reads them
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(observations.data()), {n, observation_size_}, torch::kFloat);
  const torch::Tensor a = (action_low_ + (policy(x, /*explore=*/false) + 1.0) * action_scale_).contiguous();
  std::copy_n(a.data_ptr<float>(), n * action_size_, actions.begin());
  return true;
}

void ActorCriticAgent::observe(const Transition& t) {
  // critics see actions in [-1, 1], whoever chose them
  to_unit(t.action.values, unit_action_.values.data());
  buffer_.add(t.observation, unit_action_, t.reward, t.next_observation, t.terminal);
  ++observed_;
}

namespace {

// The values of `pass`'s members at the one row x = (s, a), into `values`.
void values_at_row(EnsemblePass& pass, const float* x, std::span<float> values) {
  pass.prepare(1);
  pass.forward(x, 0, 0, pass.members());
  for (size_t m = 0; m < values.size(); ++m) values[m] = pass.output(static_cast<int64_t>(m))[0];
}

}  // namespace

void ActorCriticAgent::q_values(std::span<const float> observation, const Action& action, std::span<float> values) {
  to_unit(action.values, unit_action_.values.data());
  float* x = q_row_.data();
  std::copy(observation.begin(), observation.end(), x);
  std::copy_n(unit_action_.values.data(), action_size_, x + observation_size_);
  values_at_row(*q_pass_, x, values);
}

void ActorCriticAgent::target_q_values(std::span<const float> observation, const Action& action,
                                       std::span<float> values) {
  to_unit(action.values, unit_action_.values.data());
  float* x = q_row_.data();
  std::copy(observation.begin(), observation.end(), x);
  std::copy_n(unit_action_.values.data(), action_size_, x + observation_size_);
  values_at_row(*target_q_pass_, x, values);
}

int64_t ActorCriticAgent::actor_batches() const {
  return config_.replay.ensemble_batches == EnsembleBatches::shared ? 1 : config_.replay.ensemble_size;
}

double ActorCriticAgent::pass_flops(double actor_passes, double critic_passes, int64_t actor_outputs) const {
  const double actor = mlp_flops(observation_size_, config_.hidden, actor_outputs);
  const double critic = mlp_flops(observation_size_ + action_size_, config_.hidden, 1);
  return static_cast<double>(config_.replay.batch_size) *
         (actor_passes * static_cast<double>(actor_batches()) * actor +
          critic_passes * static_cast<double>(config_.replay.ensemble_size) * critic);
}

torch::Tensor ActorCriticAgent::flat(const torch::Tensor& per_member) const {
  if (config_.replay.ensemble_batches == EnsembleBatches::shared) return per_member[0];
  return per_member.reshape({-1, per_member.size(2)});
}

const float* ActorCriticAgent::critic_rows(const float* observations, const float* actions, int64_t n) {
  const int64_t in = observation_size_ + action_size_;
  if (critic_input_.size() < static_cast<size_t>(n * in)) critic_input_.resize(static_cast<size_t>(n * in));
  float* row = critic_input_.data();
  for (int64_t i = 0; i < n; ++i, row += in) {
    std::copy_n(observations + i * observation_size_, observation_size_, row);
    std::copy_n(actions + i * action_size_, action_size_, row + observation_size_);
  }
  return critic_input_.data();
}

const float* ActorCriticAgent::lowest_target(const float* next_observations, const float* next_actions, int64_t n) {
  const int64_t all = config_.replay.ensemble_size, m = config_.replay.target_critics;
  const int64_t k = m > 0 ? std::min(m, all) : all;
  const float* x = critic_rows(next_observations, next_actions, n);
  EnsemblePass& targets = *target_pass_;
  targets.prepare(n);
  for_ranges(work_, k, [&](int64_t first, int64_t count) { targets.forward(x, 0, first, count); });
  if (lowest_.size() < static_cast<size_t>(n)) lowest_.resize(static_cast<size_t>(n));
  std::copy_n(targets.output(0), n, lowest_.data());
  for (int64_t m = 1; m < k; ++m) {
    const float* q = targets.output(m);
    for (int64_t i = 0; i < n; ++i) lowest_[static_cast<size_t>(i)] = std::min(lowest_[static_cast<size_t>(i)], q[i]);
  }
  return lowest_.data();
}

EnsemblePass& ActorCriticAgent::critics_on_rows(const float* observations, const float* actions, int64_t n,
                                                int64_t members) {
  const float* x = critic_rows(observations, actions, n);
  EnsemblePass& critics = *critic_pass_;
  critics.prepare(n);
  for_ranges(work_, members, [&](int64_t first, int64_t count) { critics.forward(x, 0, first, count); });
  return critics;
}

const float* ActorCriticAgent::actions_grad(int64_t members) {
  EnsemblePass& critics = *critic_pass_;
  const int64_t n = critics.rows(), in = critics.inputs();
  if (input_grads_.size() < static_cast<size_t>(members * n * in))
    input_grads_.resize(static_cast<size_t>(members * n * in));
  if (action_grads_.size() < static_cast<size_t>(n * action_size_))
    action_grads_.resize(static_cast<size_t>(n * action_size_));
  for_ranges(work_, members, [&](int64_t first, int64_t count) {
    critics.backward(first, count, /*weight_grads=*/false, input_grads_.data() + first * n * in, n * in);
  });
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < action_size_; ++j) {
      float sum = 0.0f;
      for (int64_t m = 0; m < members; ++m)
        sum += input_grads_[static_cast<size_t>((m * n + i) * in + observation_size_ + j)];
      action_grads_[static_cast<size_t>(i * action_size_ + j)] = sum;
    }
  return action_grads_.data();
}

const torch::Tensor& ActorCriticAgent::bootstrap_target(const ReplayBatch& batch, const float* next_values) {
  const int64_t k = config_.replay.ensemble_size, b = config_.replay.batch_size;
  const bool shared = config_.replay.ensemble_batches == EnsembleBatches::shared;
  if (!target_.defined()) target_ = torch::empty({k, b});
  // shared batches: every member's rows are member 0's
  const torch::Tensor rewards = shared ? batch.rewards[0] : batch.rewards.contiguous();
  const torch::Tensor terminals = shared ? batch.terminals[0] : batch.terminals.contiguous();
  const float* r = rewards.data_ptr<float>();
  const float* d = terminals.data_ptr<float>();
  const float gamma = static_cast<float>(config_.replay.gamma);
  float* y = target_.data_ptr<float>();
  for (int64_t m = 0; m < k; ++m)
    for (int64_t i = 0; i < b; ++i) {
      const int64_t j = shared ? i : m * b + i;
      y[m * b + i] = r[j] + gamma * (1.0f - d[j]) * next_values[j];
    }
  return target_;
}

double ActorCriticAgent::step_critics(const ReplayBatch& batch, const torch::Tensor& target) {
  const int64_t k = config_.replay.ensemble_size, b = config_.replay.batch_size;
  const int64_t in = observation_size_ + action_size_;
  // shared batches: one [B, in] block every member reads; independent ones: [K, B, in]
  const bool shared = config_.replay.ensemble_batches == EnsembleBatches::shared;
  const torch::Tensor observations = shared ? batch.observations[0] : batch.observations.contiguous();
  const torch::Tensor actions = shared ? batch.actions[0] : batch.actions.contiguous();
  const float* x = critic_rows(observations.data_ptr<float>(), actions.data_ptr<float>(), shared ? b : k * b);
  const torch::Tensor y = target.contiguous();  // [K, B]
  const float* wanted = y.data_ptr<float>();
  critics_->define_weight_grads();
  zero_gradients(*critic_optimizer_);
  EnsemblePass& critics = *critic_pass_;
  critics.prepare(b);
  // member by member: the mean squared error over its batch; each member's gradient is its own loss's
  for_ranges(work_, k, [&](int64_t first, int64_t count) {
    critics.forward(x, shared ? 0 : b * in, first, count);
    for (int64_t m = first; m < first + count; ++m) {
      const float* q = critics.output(m);
      const float* t = wanted + m * b;
      float* g = critics.output_grad(m);
      double loss = 0.0;
      for (int64_t i = 0; i < b; ++i) {
        const float error = q[i] - t[i];
        loss += static_cast<double>(error) * error;
        g[i] = 2.0f * error / static_cast<float>(b);
      }
      member_losses_[static_cast<size_t>(m)] = loss / static_cast<double>(b);
    }
    critics.backward(first, count, /*weight_grads=*/true);
  });
  fused_adam_step(*critic_optimizer_, work_);
  double sum = 0.0;
  for (double loss : member_losses_) sum += loss;
  return sum / static_cast<double>(k);
}

namespace {

// to <- tau * from + (1 - tau) * to over piece `piece` of `pieces` of `count` tensors end to end,
// to_at(i) and from_at(i) the i-th tensor of each network (of one shape, or it throws)
template <class To, class From>
void polyak_piece(size_t count, To to_at, From from_at, double tau, int64_t piece, int64_t pieces) {
  int64_t total = 0;
  for (size_t i = 0; i < count; ++i) {
    if (to_at(i).numel() != from_at(i).numel())
      throw std::invalid_argument("polyak_average: the networks' shapes differ");
    total += to_at(i).numel();
  }
  const float keep = static_cast<float>(1.0 - tau), take = static_cast<float>(tau);
  for_piece_spans(
      count, [&](size_t i) { return to_at(i).numel(); }, total, piece, pieces,
      [&](size_t i, int64_t begin, int64_t end) {
        float* t = to_at(i).template data_ptr<float>();
        const float* o = from_at(i).template data_ptr<float>();
        for (int64_t j = begin; j < end; ++j) t[j] = t[j] * keep + take * o[j];
      });
}

}  // namespace

void polyak_average(torch::nn::Module& target, torch::nn::Module& online, double tau) {
  torch::NoGradGuard no_grad;
  const auto to = target.parameters(), from = online.parameters();
  if (to.size() != from.size()) throw std::invalid_argument("polyak_average: the networks' shapes differ");
  polyak_piece(
      to.size(), [&](size_t i) -> const torch::Tensor& { return to[i]; },
      [&](size_t i) -> const torch::Tensor& { return from[i]; }, tau, 0, 1);
}

void polyak_average(EnsembleMlpImpl& target, const EnsembleMlpImpl& online, double tau) {
  polyak_average(target, online, tau, 0, 1);
}

int64_t polyak_pieces(const EnsembleMlpImpl& net) {
  int64_t total = 0;
  for (const auto* layer : {&net.layer_weights(), &net.layer_biases()})
    for (const auto& p : *layer) total += p.numel();
  return element_pieces(total);
}

void polyak_average(EnsembleMlpImpl& target, const EnsembleMlpImpl& online, double tau, int64_t piece, int64_t pieces) {
  // the weights, then the biases, end to end
  const auto &to_w = target.layer_weights(), &to_b = target.layer_biases();
  const auto &from_w = online.layer_weights(), &from_b = online.layer_biases();
  if (to_w.size() != from_w.size() || to_b.size() != from_b.size())
    throw std::invalid_argument("polyak_average: the networks' shapes differ");
  const size_t layers = to_w.size();
  polyak_piece(
      layers + to_b.size(), [&](size_t i) -> const torch::Tensor& { return i < layers ? to_w[i] : to_b[i - layers]; },
      [&](size_t i) -> const torch::Tensor& { return i < layers ? from_w[i] : from_b[i - layers]; }, tau, piece,
      pieces);
}

void ActorCriticAgent::soft_update(EnsembleMlpImpl& target, const EnsembleMlpImpl& online) const {
  const int64_t pieces = polyak_pieces(online);
  for_ranges(work_, pieces, [&](int64_t first, int64_t count) {
    for (int64_t piece = first; piece < first + count; ++piece)
      polyak_average(target, online, config_.tau, piece, pieces);
  });
}

UpdateStats ActorCriticAgent::update() {
  UpdateStats stats;
  if (buffer_.size() < std::max(config_.replay.learning_starts, int64_t{1}) ||
      observed_ % config_.replay.train_every != 0)
    return stats;
  buffer_.sample_into(rng_, config_.replay.ensemble_size, config_.replay.batch_size,
                      config_.replay.ensemble_batches == EnsembleBatches::independent, batch_);
  stats.loss = learn(batch_);
  stats.updated = true;
  ++updates_;
  if (!std::isfinite(stats.loss))
    throw NumericalError(name_ + " agent: the critic loss is not finite at update " + std::to_string(updates_) +
                         " (try smaller learning rates)");
  return stats;
}

template <class Self, class Archive>
void ActorCriticAgent::checkpoint_parts(Self& self, Archive& a) {
  a.part("critics", *self.critics_);
  a.part("target_critics", *self.target_critics_);
  a.part("critic_optimizer", *self.critic_optimizer_);
  a.part("buffer", self.buffer_);
  a.nested("algorithm", [&self](auto& algorithm) {
    if constexpr (std::is_const_v<Self>)
      self.save_algorithm(algorithm);
    else
      self.load_algorithm(algorithm);
  });
  a.rng("rng", self.rng_);
  a.counters("counters", self.observed_, self.updates_);
}

void ActorCriticAgent::save(const std::string& path) const {
  archive::save_to_file(path, [this](archive::Writer& a) { checkpoint_parts(*this, a); });
}

void ActorCriticAgent::load(const std::string& path) {
  archive::load_from_file(path, [this](archive::Reader& a) { checkpoint_parts(*this, a); });
}

std::optional<AgentNetworks> ActorCriticAgent::networks() const {
  AgentNetworks n{observation_space_, action_space_, policy_network().dense(action_size_), critics_->dense()};
  return n;
}

bool ActorCriticAgent::load_networks(const std::string& path) {
  archive::load_from_file(path, [this](archive::Reader& a) {
    a.part("critics", *critics_);
    auto& policy = const_cast<EnsembleMlpImpl&>(policy_network());
    a.nested("algorithm", [&policy](archive::Reader& algorithm) { algorithm.part("actor", policy); });
  });
  return true;
}

}  // namespace lnt
