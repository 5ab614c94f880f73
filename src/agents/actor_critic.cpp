// Shared machinery of the off-policy actor-critics.
#include "lnt/agents/actor_critic.hpp"

#include <algorithm>
#include <cmath>

#include "lnt/agents/archive.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

ActorCriticAgent::ActorCriticAgent(const ActorCriticConfig& config, const Space& observation_space,
                                   const Space& action_space, uint64_t seed, std::string name)
    : config_(config),
      name_(std::move(name)),
      observation_size_(observation_space.flat_size()),
      action_size_(action_space.flat_size()),
      rng_(seed),
      critics_(nullptr),
      target_critics_(nullptr),
      buffer_(checked_replay_capacity(config.replay.buffer_size, observation_space.flat_size(), action_space.flat_size(),
                                      name_),
              observation_space.flat_size(), action_space.flat_size()) {
  if (action_space.is_discrete())
    throw ConfigError(name_ + ".algo needs a box action space; this environment's actions are " +
                      action_space.describe() + " (use algo = \"ddqn\")");
  std::vector<float> low = action_space.low, scale(action_space.low.size());
  for (size_t i = 0; i < low.size(); ++i) scale[i] = 0.5f * (action_space.high[i] - action_space.low[i]);
  action_low_ = torch::tensor(low);
  action_scale_ = torch::tensor(scale);

  EnsembleMlpOptions critic{config.replay.ensemble_size, observation_size_ + action_size_, 1, config.hidden, seed + 1};
  critics_ = EnsembleMlp(critic);
  target_critics_ = EnsembleMlp(critic);
  target_critics_->copy_parameters_from(*critics_);
  for (auto& p : target_critics_->parameters()) p.set_requires_grad(false);
  critic_optimizer_ = std::make_unique<torch::optim::Adam>(critics_->parameters(),
                                                           torch::optim::AdamOptions(config.critic_learning_rate));
  input_ = torch::zeros({1, observation_size_});
  unit_action_.values.assign(static_cast<size_t>(action_size_), 0.0f);
}

void ActorCriticAgent::to_unit(std::span<const float> env_action, float* unit) const {
  const float* low = action_low_.data_ptr<float>();
  const float* scale = action_scale_.data_ptr<float>();
  for (int64_t i = 0; i < action_size_; ++i)
    unit[i] = std::clamp((env_action[i] - low[i]) / scale[i] - 1.0f, -1.0f, 1.0f);
}

bool ActorCriticAgent::warming_up() const { return buffer_.size() < config_.replay.learning_starts; }

void ActorCriticAgent::act(std::span<const float> observation, bool explore, Action& action) {
  float* unit = unit_action_.values.data();
  if (explore && warming_up()) {
    // warm-up: uniform random actions fill the buffer
    std::uniform_real_distribution<float> uniform(-1.0f, 1.0f);
    for (int64_t i = 0; i < action_size_; ++i) unit[i] = uniform(rng_);
  } else {
    torch::NoGradGuard no_grad;
    std::copy(observation.begin(), observation.end(), input_.data_ptr<float>());
    const torch::Tensor a = policy(input_, explore).contiguous();
    std::copy_n(a.data_ptr<float>(), action_size_, unit);
  }
  const float* low = action_low_.data_ptr<float>();
  const float* scale = action_scale_.data_ptr<float>();
  for (int64_t i = 0; i < action_size_; ++i) action.values[i] = low[i] + (unit[i] + 1.0f) * scale[i];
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

void ActorCriticAgent::q_values(std::span<const float> observation, const Action& action, std::span<float> values) {
  torch::NoGradGuard no_grad;
  to_unit(action.values, unit_action_.values.data());
  std::copy(observation.begin(), observation.end(), input_.data_ptr<float>());
  const torch::Tensor a = torch::from_blob(unit_action_.values.data(), {1, action_size_});
  const torch::Tensor q = critics_->forward(torch::cat({input_, a}, 1)).reshape({-1}).contiguous();
  std::copy_n(q.data_ptr<float>(), values.size(), values.begin());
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

namespace {

// The critics' values [K, N] at x [N, in] as one node of the actor's graph, whose forward and
// backward passes run member range by member range through the work share. The gradient it
// hands back is the per-member gradients summed over members, as an expanded input's would be.
struct CriticValuesForActor : torch::autograd::Function<CriticValuesForActor> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               ActorCriticAgent::ActorPass* pass) {
    ctx->saved_data["pass"] = reinterpret_cast<int64_t>(pass);
    const int64_t k = pass->critics->members(), n = x.size(0), width = x.size(1);
    pass->inputs.assign(static_cast<size_t>(k), torch::Tensor());
    pass->values.assign(static_cast<size_t>(k), torch::Tensor());
    torch::Tensor q = torch::empty({k, n});
    const torch::Tensor input = x.detach();
    for_ranges(pass->work, k, [&](int64_t first, int64_t count) {
      torch::AutoGradMode grad_mode(true);
      torch::Tensor leaf = input.unsqueeze(0).expand({count, n, width});
      leaf.set_requires_grad(true);
      torch::Tensor values = pass->critics->forward_members(leaf, first, count, WeightGrad::none).squeeze(-1);
      q.narrow(0, first, count).copy_(values.detach());
      pass->inputs[first] = std::move(leaf);
      pass->values[first] = std::move(values);
    });
    // the ranges this pass was cut into, in order: the backward pass goes through the same graphs
    pass->firsts.clear();
    for (int64_t m = 0; m < k; ++m)
      if (pass->values[m].defined()) pass->firsts.push_back(m);
    return q;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    auto* pass = reinterpret_cast<ActorCriticAgent::ActorPass*>(ctx->saved_data["pass"].toInt());
    const torch::Tensor& grad = grads[0];  // [K, N]
    const int64_t k = pass->critics->members();
    torch::Tensor per_member = torch::empty({k, grad.size(1), pass->inputs[0].size(2)});
    const auto ranges = static_cast<int64_t>(pass->firsts.size());
    for_ranges(pass->work, ranges, [&](int64_t first_range, int64_t range_count) {
      for (int64_t r = first_range; r < first_range + range_count; ++r) {
        const int64_t first = pass->firsts[r], count = pass->values[first].size(0);
        const auto g =
            torch::autograd::grad({pass->values[first]}, {pass->inputs[first]}, {grad.narrow(0, first, count)});
        per_member.narrow(0, first, count).copy_(g[0]);
      }
    });
    pass->inputs.clear();
    pass->values.clear();
    return {per_member.sum({0}, /*keepdim=*/true).squeeze(0), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor ActorCriticAgent::critic_values_for_actor(const torch::Tensor& observations,
                                                        const torch::Tensor& actions) {
  actor_pass_.critics = critics_.get();
  actor_pass_.work = work_;
  return CriticValuesForActor::apply(torch::cat({observations, actions}, -1), &actor_pass_);
}

torch::Tensor ActorCriticAgent::target_minimum(const torch::Tensor& next_observations,
                                               const torch::Tensor& next_actions) {
  // every target critic on every member's batch, then the minimum over critics
  const int64_t k = config_.replay.ensemble_size, b = config_.replay.batch_size;
  const torch::Tensor x = torch::cat({next_observations, next_actions}, -1);  // [M*B, in]
  torch::Tensor q = torch::empty({k, x.size(0)});                             // [K, M*B]
  for_ranges(work_, k, [&](int64_t first, int64_t count) {
    torch::NoGradGuard no_grad;
    q.narrow(0, first, count).copy_(target_critics_->forward_members(x, first, count, WeightGrad::none).squeeze(-1));
  });
  const torch::Tensor lowest = std::get<0>(q.min(0));  // [M*B]
  if (config_.replay.ensemble_batches == EnsembleBatches::shared) return lowest.unsqueeze(0).expand({k, b});
  return lowest.view({k, b});
}

double ActorCriticAgent::step_critics(const ReplayBatch& batch, const torch::Tensor& target) {
  const int64_t k = config_.replay.ensemble_size;
  const torch::Tensor x = torch::cat({batch.observations, batch.actions}, -1);  // [K, B, in]
  critic_optimizer_->zero_grad();
  critics_->define_weight_grads();
  torch::Tensor losses = torch::empty({k});
  // member by member: mean over the batch; each member's gradient is its own loss's
  for_ranges(work_, k, [&](int64_t first, int64_t count) {
    torch::AutoGradMode grad_mode(true);
    const torch::Tensor q =
        critics_->forward_members(x.narrow(0, first, count), first, count, WeightGrad::accumulate).squeeze(-1);
    const torch::Tensor loss = (q - target.narrow(0, first, count)).pow(2).mean(1);  // [count]
    loss.sum().backward();
    losses.narrow(0, first, count).copy_(loss.detach());
  });
  critic_optimizer_->step();
  return losses.sum().item<double>() / static_cast<double>(k);
}

void polyak_average(torch::nn::Module& target, torch::nn::Module& online, double tau) {
  torch::NoGradGuard no_grad;
  auto t = target.parameters();
  auto o = online.parameters();
  for (size_t i = 0; i < t.size(); ++i) t[i].mul_(1.0 - tau).add_(o[i], tau);
}

UpdateStats ActorCriticAgent::update() {
  UpdateStats stats;
  if (buffer_.size() < std::max(config_.replay.learning_starts, int64_t{1}) || observed_ % config_.replay.train_every != 0)
    return stats;
  const ReplayBatch batch = buffer_.sample(rng_, config_.replay.ensemble_size, config_.replay.batch_size,
                                           config_.replay.ensemble_batches == EnsembleBatches::independent);
  stats.loss = learn(batch);
  stats.updated = true;
  ++updates_;
  if (!std::isfinite(stats.loss))
    throw NumericalError(name_ + " agent: the critic loss is not finite at update " + std::to_string(updates_) +
                         " (try smaller learning rates)");
  return stats;
}

void ActorCriticAgent::save(const std::string& path) const {
  torch::serialize::OutputArchive out, algorithm;
  archive::write(out, "critics", *critics_);
  archive::write(out, "target_critics", *target_critics_);
  archive::write(out, "critic_optimizer", *critic_optimizer_);
  archive::write(out, "buffer", buffer_);
  save_algorithm(algorithm);
  out.write("algorithm", algorithm);
  archive::write_rng(out, "rng", rng_);
  archive::write_counters(out, "counters", {observed_, updates_});
  archive::save_file(out, path);
}

void ActorCriticAgent::load(const std::string& path) {
  torch::serialize::InputArchive in, algorithm;
  in.load_from(path);
  archive::read(in, "critics", *critics_);
  archive::read(in, "target_critics", *target_critics_);
  archive::read(in, "critic_optimizer", *critic_optimizer_);
  archive::read(in, "buffer", buffer_);
  in.read("algorithm", algorithm);
  load_algorithm(algorithm);
  archive::read_rng(in, "rng", rng_);
  archive::read_counters(in, "counters", {&observed_, &updates_});
}

}  // namespace lnt
