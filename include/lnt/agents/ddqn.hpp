// Double DQN for discrete actions, with an ensemble of K critics held as one
// batched network. The reset agent's K critics feed the early-abort rules.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/ensemble_pass.hpp"
#include "lnt/agents/replay_buffer.hpp"
#include "lnt/agents/replay_config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/target_critics.hpp"

namespace lnt {

// Double DQN hyperparameters (defaults: the spec's gridworld settings, smaller networks).
struct DdqnConfig {
  std::vector<int64_t> hidden{64, 64};
  double learning_rate = 2.5e-4;
  ReplayConfig replay{.batch_size = 32,
                      .buffer_size = 100000,
                      .learning_starts = 500,
                      .ensemble_size = 1,
                      .ensemble_batches = EnsembleBatches::independent};
  int64_t target_update_period = 250;
  double epsilon_start = 0.5;
  double epsilon_end = 0.01;
  int64_t epsilon_decay_steps = 10000;

  void fields(FieldVisitor& v) {
    v.integer_list("hidden", hidden, {1, 8192}, "Hidden layer widths of each critic.");
    v.number("learning_rate", learning_rate, {0.0, 1.0, true}, "Adam step size.");
    replay.fields(v);
    v.integer("target_update_period", target_update_period, {1}, "Updates between target-network copies.");
    v.number("epsilon_start", epsilon_start, {0.0, 1.0}, "Exploration rate at the first action.");
    v.number("epsilon_end", epsilon_end, {0.0, 1.0}, "Exploration rate after the decay.");
    v.integer("epsilon_decay_steps", epsilon_decay_steps, {0}, "Exploring actions over which epsilon decays linearly.");
  }
  double discount() const { return replay.gamma; }
};

class DdqnAgent : public Agent,
                  public TargetCritics,
                  public CriticValues,
                  public BatchedPolicy,
                  public NetworkAccess,
                  public WorkSharing,
                  public UpdateCost {
 public:
  // `name` appears in error messages ("forward", "reset").
  DdqnAgent(const DdqnConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
            std::string name);

  void act(std::span<const float> observation, bool explore, Action& action) override;
  bool act_batch(std::span<const float> observations, std::span<float> actions) override;  // One pass.
  void observe(const Transition& transition) override;
  UpdateStats update() override;
  int64_t ensemble_size() const override { return config_.replay.ensemble_size; }
  void q_values(std::span<const float> observation, const Action& action, std::span<float> values) override;
  void target_q_values(std::span<const float> observation, const Action& action, std::span<float> values) final;
  // Online and target network on s', online forward and backward on s: five passes of K members.
  double update_flops() const override;
  void save(const std::string& path) const override;
  void load(const std::string& path) override;
  std::optional<AgentNetworks> networks() const override;  // The online members, as policy and critics.
  bool load_networks(const std::string& path) override;    // The online members alone.
  // The K members' passes of an update are shared with `work` member range by member range.
  void share_work(WorkShare* work) override { work_ = work; }

  // The exploration rate the next exploring action uses.
  double epsilon() const;
  // All K x A values Q_k(observation, .), row-major (tests, diagnostics).
  torch::Tensor all_q_values(std::span<const float> observation);
  int64_t updates() const { return updates_; }

 private:
  // One gradient step of every member on its minibatch, all by hand: the double DQN target, the
  // Huber loss (mean over the batch) and its gradient. Returns the members' summed loss.
  double learn(const ReplayBatch& batch);
  // The checkpoint's parts, named once for save (Self const, a Writer) and load (a Reader).
  template <class Self, class Archive>
  static void checkpoint_parts(Self& self, Archive& archive);
  torch::Tensor observation_tensor(std::span<const float> observation);
  // Every online member's values at one observation: output(m) is [A] (until the next call).
  const EnsemblePass& values_at(std::span<const float> observation);

  DdqnConfig config_;
  std::string name_;
  Space observation_space_, action_space_;
  int64_t observation_size_;
  int64_t num_actions_;
  EnsembleMlp online_;
  EnsembleMlp target_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  ReplayBuffer buffer_;
  ReplayBatch batch_;  // The update's batch, sampled into the same memory each time.
  std::mt19937_64 rng_;
  torch::Tensor input_;  // [1, obs] scratch for acting.
  WorkShare* work_ = nullptr;
  std::optional<EnsemblePass> online_pass_, target_pass_;  // The update's passes, written by hand.
  std::optional<EnsemblePass> act_pass_;                   // The online members on one observation.
  std::optional<EnsemblePass> target_act_pass_;            // The target members on one observation.
  std::vector<double> member_losses_;                      // Scratch: each member's loss.
  std::vector<float> wanted_;                              // Scratch: the target of each member's rows, [K, B].
  int64_t explore_steps_ = 0;
  int64_t observed_ = 0;
  int64_t updates_ = 0;
};

}  // namespace lnt
