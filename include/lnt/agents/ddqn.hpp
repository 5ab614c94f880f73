// Double DQN for discrete actions, with an ensemble of K critics held as one
// batched network. The reset agent's K critics feed the early-abort rules.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include <torch/torch.h>

#include "lnt/agents/ensemble_mlp.hpp"
#include "lnt/agents/replay_buffer.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

// How the K ensemble members get their minibatches.
enum class EnsembleBatches {
  independent,  // Each member samples its own batch: online bootstrap, diverse members.
  shared,       // One batch for all: members differ by their initialisation only.
};

std::string to_string(EnsembleBatches batches);

// Double DQN hyperparameters (defaults: the spec's gridworld settings, smaller networks).
struct DdqnConfig {
  std::vector<int64_t> hidden{64, 64};   // Hidden layer widths of each critic.
  double learning_rate = 2.5e-4;         // Adam step size.
  double gamma = 0.99;                   // Discount factor.
  int64_t batch_size = 32;               // Transitions per member per update.
  int64_t buffer_size = 100000;          // Replay capacity.
  int64_t learning_starts = 500;         // Transitions stored before the first update.
  int64_t train_every = 1;               // Stored transitions between updates.
  int64_t target_update_period = 250;    // Updates between target-network copies.
  double epsilon_start = 0.5;            // Exploration rate at the first action.
  double epsilon_end = 0.01;             // Exploration rate after the decay.
  int64_t epsilon_decay_steps = 10000;   // Exploring actions over which epsilon decays linearly.
  int64_t ensemble_size = 1;             // K, the number of critics.
  EnsembleBatches ensemble_batches = EnsembleBatches::independent;  // Minibatches per member.
};

class DdqnAgent : public Agent {
 public:
  // `name` appears in error messages ("forward", "reset").
  DdqnAgent(const DdqnConfig& config, const Space& observation_space, const Space& action_space,
            uint64_t seed, std::string name);

  void act(std::span<const float> observation, bool explore, Action& action) override;
  void observe(const Transition& transition) override;
  UpdateStats update() override;
  int64_t ensemble_size() const override { return config_.ensemble_size; }
  void q_values(std::span<const float> observation, const Action& action,
                std::span<float> values) override;
  void save(const std::string& path) const override;
  void load(const std::string& path) override;

  // The exploration rate the next exploring action uses.
  double epsilon() const;
  // All K x A values Q_k(observation, .), row-major (tests, diagnostics).
  torch::Tensor all_q_values(std::span<const float> observation);
  int64_t updates() const { return updates_; }

 private:
  torch::Tensor observation_tensor(std::span<const float> observation);

  DdqnConfig config_;
  std::string name_;
  int64_t observation_size_;
  int64_t num_actions_;
  EnsembleMlp online_;
  EnsembleMlp target_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  ReplayBuffer buffer_;
  std::mt19937_64 rng_;
  torch::Tensor input_;  // [1, obs] scratch for acting.
  int64_t explore_steps_ = 0;
  int64_t observed_ = 0;
  int64_t updates_ = 0;
};

}  // namespace lnt
