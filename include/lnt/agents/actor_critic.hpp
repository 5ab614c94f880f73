// The machinery SAC, TD3 and DDPG share: box actions scaled to [-1, 1], a
// replay buffer, an ensemble of K critics as one batched network with its
// target copy, Polyak averaging, readiness and NaN checks, save and load.
// Each algorithm supplies its policy and its update in a file of its own.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/replay_buffer.hpp"
#include "lnt/agents/replay_config.hpp"
#include "lnt/core/agent.hpp"

namespace lnt {

// Hyperparameters every off-policy actor-critic here has.
struct ActorCriticConfig {
  std::vector<int64_t> hidden{256, 256};
  double actor_learning_rate = 3e-4;
  double critic_learning_rate = 3e-4;
  double tau = 0.005;
  ReplayConfig replay;

  void fields(FieldVisitor& v) {
    v.integer_list("hidden", hidden, {1, 8192}, "Hidden layer widths of the actor and of each critic.");
    v.number("actor_learning_rate", actor_learning_rate, {0.0, 1.0, true}, "Adam step size of the actor.");
    v.number("critic_learning_rate", critic_learning_rate, {0.0, 1.0, true}, "Adam step size of the critics.");
    v.number("tau", tau, {0.0, 1.0, true}, "Polyak factor of the target networks.");
    replay.fields(v);
  }
};

// target <- tau * online + (1 - tau) * target, parameter by parameter.
void polyak_average(torch::nn::Module& target, torch::nn::Module& online, double tau);

class ActorCriticAgent : public Agent {
 public:
  void act(std::span<const float> observation, bool explore, Action& action) final;
  bool act_batch(std::span<const float> observations, std::span<float> actions) final;  // One policy pass.
  bool warming_up() const final;  // Until learning_starts transitions are stored.
  void observe(const Transition& transition) final;
  UpdateStats update() final;
  int64_t ensemble_size() const final { return config_.replay.ensemble_size; }
  void q_values(std::span<const float> observation, const Action& action, std::span<float> values) final;
  // The critics' passes of an update are shared with `work` member range by member range.
  void share_work(WorkShare* work) final { work_ = work; }
  void save(const std::string& path) const final;
  void load(const std::string& path) final;

  int64_t updates() const { return updates_; }

 protected:
  // The passes of one update, per sample of a member's batch: B * (actor
  // passes * M * actor FLOPs + critic passes * K critic FLOPs), M the members
  // whose batches the actor sees (1 with shared batches, K otherwise).
  double pass_flops(double actor_passes, double critic_passes, int64_t actor_outputs) const;
  // M: 1 with shared minibatches, K with independent ones.
  int64_t actor_batches() const;

  ActorCriticAgent(const ActorCriticConfig& config, const Space& observation_space, const Space& action_space,
                   uint64_t seed, std::string name);

  // The policy's action for observations [N, obs], in [-1, 1]^act: [N, act].
  virtual torch::Tensor policy(const torch::Tensor& observations, bool explore) = 0;
  // One learning step on a batch; returns the mean critic loss.
  virtual double learn(const ReplayBatch& batch) = 0;
  // The algorithm's own state (actor, its optimiser, noise...), for checkpoints.
  virtual void save_algorithm(torch::serialize::OutputArchive& archive) const = 0;
  virtual void load_algorithm(torch::serialize::InputArchive& archive) = 0;

  // The online critics' values for the actor's loss, [K, M*B]: gradients flow
  // back to the actions only, none into the critics' own weights (which the
  // actor step does not change; their next step would clear them). Forward
  // and back, the members' passes are shared with the work share.
  torch::Tensor critic_values_for_actor(const torch::Tensor& observations, const torch::Tensor& actions);
  // min_k of the target critics at (s', a'), laid out like the batch: [K, B].
  torch::Tensor target_minimum(const torch::Tensor& next_observations, const torch::Tensor& next_actions);
  // A gradient step of the critics towards `target` [K, B]; returns the mean loss per member.
  double step_critics(const ReplayBatch& batch, const torch::Tensor& target);
  // target <- tau * online + (1 - tau) * target, with this agent's tau.
  void soft_update(torch::nn::Module& target, torch::nn::Module& online) const {
    polyak_average(target, online, config_.tau);
  }
  // The batch's observations as [N, obs] (member 0 for shared batches, all members otherwise).
  torch::Tensor flat(const torch::Tensor& per_member) const;

  ActorCriticConfig config_;
  std::string name_;
  int64_t observation_size_;
  int64_t action_size_;
  std::mt19937_64 rng_;
  EnsembleMlp critics_;
  EnsembleMlp target_critics_;
  std::unique_ptr<torch::optim::Adam> critic_optimizer_;
  WorkShare* work_ = nullptr;

 public:
  // The graphs of one actor pass through the critics, per member range (indexed by its first
  // member), kept from the forward pass to the backward one.
  struct ActorPass {
    EnsembleMlpImpl* critics = nullptr;
    WorkShare* work = nullptr;
    std::vector<torch::Tensor> inputs, values;  // [count, N, in] leaves and their [count, N] values
    std::vector<int64_t> firsts;                // The first member of each range, in order.
  };

 private:
  ActorPass actor_pass_;
  void to_unit(std::span<const float> env_action, float* unit) const;

  torch::Tensor action_low_, action_scale_;  // env action = low + (unit + 1) * scale
  ReplayBuffer buffer_;
  torch::Tensor input_;             // [1, obs] scratch for acting.
  Action unit_action_;              // Scratch: an action in [-1, 1].
  int64_t observed_ = 0;
  int64_t updates_ = 0;
};

}  // namespace lnt
