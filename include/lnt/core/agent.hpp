// The agent interface the Leave No Trace trainer holds: act, observe a
// transition, update, save and load. What only some agents offer (the K critic
// values Q_k(s, a) a reset agent must have, a batched policy, their networks,
// shared work, update FLOPs) are facets (agent_facets.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "lnt/core/space.hpp"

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
// it updates, the pieces it shares through its WorkSharing facet may run on another).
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
  // Save all learning state (networks, optimiser, replay buffer, generator, counters).
  // Throws IoError naming the file when it cannot be written (a full disk).
  virtual void save(const std::string& path) const = 0;
  // Load what save() wrote; the agent must have been built with the same config.
  virtual void load(const std::string& path) = 0;
};

}  // namespace lnt
