// The agent interface the Leave No Trace trainer holds: act, observe a
// transition, update, and (for the reset agent) the K critic values Q_k(s, a).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "lnt/core/agent_networks.hpp"
#include "lnt/core/space.hpp"
#include "lnt/core/work_share.hpp"

namespace lnt {

// Which of the two agents of Leave No Trace an agent is; their defaults may differ.
enum class AgentRole {
  forward,  // Learns the task.
  reset,    // Learns to return to the start; its critics veto forward actions.
};

// One transition as the agent sees it, with the agent's own reward.
// `terminal` is true only for a true terminal state (no bootstrapping);
// truncations (time limit, early abort) are not terminal.
struct Transition {
  std::span<const float> observation;
  const Action& action;
  double reward;
  std::span<const float> next_observation;
  bool terminal;
};

// What one call to update() did.
struct UpdateStats {
  bool updated = false;  // Whether a gradient step was taken.
  double loss = 0.0;     // The critic loss of that step (mean over the ensemble).
};

// A learning agent. Not thread-safe: one thread at a time drives an agent (while
// it updates, the pieces it shares through share_work() may run on another).
class Agent {
 public:
  virtual ~Agent() = default;

  // Choose an action for `observation`, exploring when `explore` is set.
  virtual void act(std::span<const float> observation, bool explore, Action& action) = 0;
  // True while act() still answers exploring calls with the warm-up's random
  // actions (nothing learnt yet). Agents without such a warm-up: false.
  virtual bool warming_up() const { return false; }
  // Store a transition for learning.
  virtual void observe(const Transition& transition) = 0;
  // Take the learning steps due after the latest observe() (none before warm-up).
  virtual UpdateStats update() = 0;
  // The best actions (those of act() with explore off) for n observations at
  // once: `observations` holds n observations one after the other, `actions`
  // n stored actions (a box action's values; a discrete action's index, as a
  // float). Returns false when the agent has no batched policy; best_actions()
  // below then asks act() one observation at a time.
  virtual bool act_batch(std::span<const float> observations, std::span<float> actions) {
    (void)observations;
    (void)actions;
    return false;
  }
  // Number K of critics whose values q_values() writes.
  virtual int64_t ensemble_size() const = 0;
  // Write the K critic values Q_k(observation, action) into `values` (size K).
  virtual void q_values(std::span<const float> observation, const Action& action,
                        std::span<float> values) = 0;
  // FLOPs of one update() that takes a gradient step, counted from the
  // networks, K and the batch (two per multiply-add; a backward pass costs
  // two forward ones); 0 when not known.
  virtual double update_flops() const { return 0.0; }
  // A thread that may take on parts of update() while it is otherwise idle
  // (nullptr: none). The agent's numbers must not depend on whether it does.
  // Agents that split nothing ignore it.
  virtual void share_work(WorkShare* work) { (void)work; }
  // Save all learning state (networks, optimiser, replay buffer, generator, counters).
  // Throws IoError naming the file when it cannot be written (a full disk).
  virtual void save(const std::string& path) const = 0;
  // Load what save() wrote; the agent must have been built with the same config.
  virtual void load(const std::string& path) = 0;
  // The networks that act() without exploring and q_values() answer with, as plain
  // numbers (exports, lnt::Policy); nullopt for an agent that cannot give them.
  virtual std::optional<AgentNetworks> networks() const { return std::nullopt; }
  // Read only those networks from a file save() wrote (no optimiser, no replay buffer);
  // false for an agent that cannot.
  virtual bool load_networks(const std::string& path) {
    (void)path;
    return false;
  }
};

// The agent's best actions for n observations (Agent::act_batch), or, for an
// agent without a batched policy, act() with explore off for each of them.
inline void best_actions(Agent& agent, const Space& action_space, std::span<const float> observations,
                         std::span<float> actions) {
  if (agent.act_batch(observations, actions)) return;
  const auto width = static_cast<size_t>(action_space.flat_size());
  const size_t n = actions.size() / width;
  if (n == 0) return;
  const size_t observation_size = observations.size() / n;
  Action action = Action::for_space(action_space);
  for (size_t i = 0; i < n; ++i) {
    agent.act(observations.subspan(i * observation_size, observation_size), /*explore=*/false, action);
    if (action_space.is_discrete())
      actions[i] = static_cast<float>(action.index);
    else
      std::copy(action.values.begin(), action.values.end(), actions.begin() + static_cast<std::ptrdiff_t>(i * width));
  }
}

}  // namespace lnt
