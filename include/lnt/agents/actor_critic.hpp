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

#include "lnt/agents/archive.hpp"
#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/ensemble_pass.hpp"
#include "lnt/agents/replay_buffer.hpp"
#include "lnt/agents/replay_config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/target_critics.hpp"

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
// The same for two ensembles of one shape, through their layers' own lists (allocates nothing).
void polyak_average(EnsembleMlpImpl& target, const EnsembleMlpImpl& online, double tau);
// Piece `piece` of `pieces` of that average (its weights and biases end to end, cut evenly): the
// pieces of one average may run on different threads, with the same result.
void polyak_average(EnsembleMlpImpl& target, const EnsembleMlpImpl& online, double tau, int64_t piece, int64_t pieces);
// The pieces the average of this network is cut into when threads share it.
int64_t polyak_pieces(const EnsembleMlpImpl& net);

class ActorCriticAgent : public Agent,
                         public TargetCritics,
                         public CriticValues,
                         public BatchedPolicy,
                         public NetworkAccess,
                         public WorkSharing,
                         public UpdateCost,
                         public ActingCopies {
 public:
  void act(std::span<const float> observation, bool explore, Action& action) final;
  bool act_batch(std::span<const float> observations, std::span<float> actions) final;  // One policy pass.
  bool warming_up() const final;  // Until learning_starts transitions are stored.
  void observe(const Transition& transition) final;
  UpdateStats update() final;
  int64_t ensemble_size() const final { return config_.replay.ensemble_size; }
  void q_values(std::span<const float> observation, const Action& action, std::span<float> values) final;
  void target_q_values(std::span<const float> observation, const Action& action, std::span<float> values) final;
  // The critics' passes of an update are shared with `work` member range by member range.
  void share_work(WorkShare* work) final { work_ = work; }
  void save(const std::string& path) const final;
  void load(const std::string& path) final;
  std::optional<AgentNetworks> networks() const final;  // The deterministic policy and the K critics.
  bool load_networks(const std::string& path) final;    // The actor and the online critics alone.
  // A copy built with a replay buffer of one transition; publish() copies the actor, both critic
  // ensembles and the warm-up's state.
  std::unique_ptr<Agent> acting_copy(uint64_t seed) const final;
  void publish(Agent& copy) const final;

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
  // The policy's action for one observation, in [-1, 1]^act, into `unit`: policy() on one row
  // by default; an algorithm may act by hand, without LibTorch's per-operation cost.
  virtual void act_unit(const float* observation, bool explore, float* unit);
  // The network whose first A outputs are the deterministic policy's unit action before tanh.
  virtual const EnsembleMlpImpl& policy_network() const = 0;
  // A new agent of this algorithm with this one's settings but a replay buffer of one transition
  // (acting_copy() makes it an acting copy).
  virtual std::unique_ptr<ActorCriticAgent> unbuffered_twin(uint64_t seed) const = 0;
  // One learning step on a batch; returns the mean critic loss.
  virtual double learn(const ReplayBatch& batch) = 0;
  // The algorithm's own state (actor, its optimiser, noise...), for checkpoints.
  virtual void save_algorithm(archive::Writer& archive) const = 0;
  virtual void load_algorithm(archive::Reader& archive) = 0;

  // min_k of the target critics at n rows (s', a'), [n] (valid until the next call).
  const float* lowest_target(const float* next_observations, const float* next_actions, int64_t n);
  // The online critics [0, members) on n rows (s, a) that all of them see: their values are in
  // output(m) of the pass returned. Write dLoss/dQ into its output_grad(m), then actions_grad()
  // gives dLoss/da [n, act], summed over the members (no gradient reaches the critics' weights).
  EnsemblePass& critics_on_rows(const float* observations, const float* actions, int64_t n, int64_t members);
  const float* actions_grad(int64_t members);
  // r + gamma (1 - d) v(s') for every member's batch, [K, B], from the values v at the flat
  // next observations [M*B] (valid until the next call).
  const torch::Tensor& bootstrap_target(const ReplayBatch& batch, const float* next_values);
  // A gradient step of the critics towards `target` [K, B]; returns the mean loss per member.
  double step_critics(const ReplayBatch& batch, const torch::Tensor& target);
  // target <- tau * online + (1 - tau) * target, with this agent's tau, its pieces shared
  // through the work share (not from within one of its ranges).
  void soft_update(EnsembleMlpImpl& target, const EnsembleMlpImpl& online) const;
  // The same for any two modules of one shape (a subclass's own networks), parameter by parameter.
  void soft_update(torch::nn::Module& target, torch::nn::Module& online) const {
    polyak_average(target, online, config_.tau);
  }
  // The batch's observations as [N, obs] (member 0 for shared batches, all members otherwise).
  torch::Tensor flat(const torch::Tensor& per_member) const;

  ActorCriticConfig config_;
  std::string name_;
  Space observation_space_, action_space_;
  int64_t observation_size_;
  int64_t action_size_;
  std::mt19937_64 rng_;
  EnsembleMlp critics_;
  EnsembleMlp target_critics_;
  std::unique_ptr<torch::optim::Adam> critic_optimizer_;
  WorkShare* work_ = nullptr;

 private:
  // The checkpoint's parts, named once for save (Self const, a Writer) and load (a Reader).
  template <class Self, class Archive>
  static void checkpoint_parts(Self& self, Archive& archive);
  void to_unit(std::span<const float> env_action, float* unit) const;
  // [n, obs + act] rows of observations beside actions, into critic_input_ (grown if needed).
  const float* critic_rows(const float* observations, const float* actions, int64_t n);

  std::optional<EnsemblePass> critic_pass_, target_pass_;   // Hand-written passes of critics_ and target_critics_.
  std::optional<EnsemblePass> q_pass_;                      // critics_ at one (s, a), for q_values().
  std::optional<EnsemblePass> target_q_pass_;               // target_critics_ at one (s, a), for target_q_values().
  std::vector<float> q_row_;                                // Scratch: q_values()' row (s, a).
  std::vector<float> critic_input_;                         // Scratch: critics' input rows.
  std::vector<double> member_losses_;                       // Scratch: each critic's loss.
  std::vector<float> lowest_, input_grads_, action_grads_;  // Scratch of lowest_target() and actions_grad().
  torch::Tensor target_;                                    // [K, B] scratch of bootstrap_target().

  torch::Tensor action_low_, action_scale_;  // env action = low + (unit + 1) * scale
  ReplayBuffer buffer_;
  ReplayBatch batch_;    // The update's batch, sampled into the same memory each time.
  torch::Tensor input_;  // [1, obs] scratch for acting.
  Action unit_action_;   // Scratch: an action in [-1, 1].
  int64_t observed_ = 0;
  int64_t updates_ = 0;
  // An acting copy: whether it warms up is what publish() last said, not its own buffer's count.
  bool acting_copy_ = false;
  bool published_warming_up_ = true;
};

}  // namespace lnt
