// The failure critic: an ensemble of K heads, one batched network, that
// estimates Q_fail(s, a), the discounted probability that the forward policy
// fails from s after a (Recovery RL's Q_risk, SQRL's Q_safe). It learns from
// every step either agent takes, with the environment's observable cost c in
// [0, 1] (StepResult::cost), towards the target
//     y = c + (1 - c) * gamma_fail * (1 - terminal) * max_k Q'_fail,k(s', a'),  a' ~ pi_forward(s'),
// with sigmoid outputs, binary cross-entropy, target heads that trail the
// online ones (Polyak averaging), and failure transitions (c > 0) oversampled
// in each minibatch. All K heads train on the same minibatch; they differ by
// their initial weights. A head starts out near a failure probability of 1%,
// not the 50% of an untrained sigmoid: nothing has failed yet, and a veto
// from the first step on would keep the run from ever learning otherwise.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/failure_critic_config.hpp"
#include "lnt/agents/replay_buffer.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/failure_estimator.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/space.hpp"

namespace lnt {

// The forward policy's actions a' at next observations: [N, obs] -> [N, stored
// action width] (env-scale values; for discrete actions the index as one float).
using PolicyActions = std::function<torch::Tensor(const torch::Tensor& observations)>;

class FailureCritic : public FailureEstimator {
 public:
  FailureCritic(const FailureCriticConfig& config, const Space& observation_space, const Space& action_space,
                uint64_t seed);

  // Store one step of either agent: its cost and whether s' is terminal.
  void observe(std::span<const float> observation, const Action& action, double cost,
               std::span<const float> next_observation, bool terminal) override;
  // A gradient step when one is due (after learning_starts steps, every
  // train_every); throws NumericalError when the loss is not finite.
  UpdateStats update(const PolicyActions& forward_policy);
  // The same, with the forward agent's best actions (best_actions()) as a'.
  UpdateStats update(Agent& forward_agent) override;
  // One minibatch as update() draws it, [1, B, ...]: failure_fraction of it
  // from the failure transitions while there are any, the rest from all.
  ReplayBatch sample();
  // The K heads' failure probabilities Q_fail,k(observation, action), in [0, 1].
  void values(std::span<const float> observation, const Action& action, std::span<float> out) override;
  // The heads' passes of update() go to `work` as a range of K (the trainer's update worker).
  void share_work(WorkShare* work) override { work_ = work; }
  // Its K heads' four passes over a batch: the target pass at (s', a'), and
  // the loss's forward and (two passes') backward. The forward agent's actions
  // at s' are the forward agent's work and are not counted.
  double update_flops() const override;

  // The target of transitions from the target heads' values at (s', a'):
  // costs [B], terminals [B] (1 for a terminal s'), next_values [K, B] -> [B].
  static torch::Tensor target(const torch::Tensor& costs, const torch::Tensor& terminals,
                              const torch::Tensor& next_values, double gamma);

  int64_t ensemble_size() const override { return config_.ensemble_size; }
  int64_t updates() const { return updates_; }
  int64_t failures_stored() const { return failures_.size(); }
  const FailureCriticConfig& config() const { return config_; }

  // Networks, optimiser, both buffers, generator and counters.
  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);
  // The same in a file of its own (a checkpoint's failure.pt); save throws
  // IoError naming the file when it cannot be written.
  void save(const std::string& path) const;
  void load(const std::string& path);

 private:
  // The checkpoint's parts, named once for save (Self const, a Writer) and load (a Reader).
  template <class Self, class Archive>
  static void checkpoint_parts(Self& self, Archive& archive);
  // Stored actions [..., stored width] as the network sees them: box actions
  // scaled to [-1, 1], a discrete index one-hot.
  torch::Tensor encode(const torch::Tensor& actions) const;
  // The heads' logits of failure for inputs [..., obs + action]: the network's
  // output plus the prior logit, log(0.01 / 0.99).
  static torch::Tensor logits(EnsembleMlp& heads, const torch::Tensor& inputs);
  static double prior_logit();  // log(0.01 / 0.99): a head starts near a failure probability of 1%.

  FailureCriticConfig config_;
  Space observation_space_, action_space_;
  int64_t observation_size_, stored_action_size_, encoded_action_size_;
  torch::Tensor action_low_, action_scale_;  // Box actions: unit = (a - low) / scale - 1.
  std::mt19937_64 rng_;
  ReplayBuffer all_, failures_;
  EnsembleMlp heads_, target_heads_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  WorkShare* work_ = nullptr;
  int64_t observed_ = 0;
  int64_t updates_ = 0;
  torch::Tensor input_;         // [1, obs + action] scratch for values().
  torch::Tensor next_actions_;  // [B, stored action] scratch for update(Agent&).
};

}  // namespace lnt
