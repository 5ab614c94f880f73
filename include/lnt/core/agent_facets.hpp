// What an agent may offer beyond lnt::Agent, as facets found at run time
// (GridCells and StateVariables are an environment's, TargetCritics an
// agent's, the same way): an agent derives from those it has, and the code
// that needs one asks facet<F>(agent), which is null when it lacks it.
//
//   CriticValues   the K critic values Q_k(s, a): what a reset agent must have
//                  (its critics veto forward actions), and lnt export's abort test
//   BatchedPolicy  the best actions of n observations in one pass
//   NetworkAccess  its networks as plain numbers, and reading only those from a
//                  checkpoint (exports, lnt::Policy, lnt eval)
//   WorkSharing    a thread that may take on parts of its update
//   UpdateCost     the FLOPs of one update, for the benchmarks
//   ActingCopies   copies that act while it learns on another thread (the real-time loop)
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "lnt/core/agent.hpp"
#include "lnt/core/agent_networks.hpp"
#include "lnt/core/space.hpp"
#include "lnt/core/work_share.hpp"

namespace lnt {

// The agent's facet F, or nullptr when it has none.
template <class F>
F* facet(Agent& agent) {
  return dynamic_cast<F*>(&agent);
}
template <class F>
const F* facet(const Agent& agent) {
  return dynamic_cast<const F*>(&agent);
}

// The K critic values of an agent's ensemble.
class CriticValues {
 public:
  virtual ~CriticValues() = default;
  // Number K of critics whose values q_values() writes.
  virtual int64_t ensemble_size() const = 0;
  // Write the K critic values Q_k(observation, action) into `values` (size K).
  virtual void q_values(std::span<const float> observation, const Action& action, std::span<float> values) = 0;
};

// The best actions (those of act() with explore off) for n observations at once.
class BatchedPolicy {
 public:
  virtual ~BatchedPolicy() = default;
  // `observations` holds n observations one after the other, `actions` n stored actions (a box
  // action's values; a discrete action's index, as a float). False when it cannot for these.
  virtual bool act_batch(std::span<const float> observations, std::span<float> actions) = 0;
};

// The networks that act() without exploring and q_values() answer with.
class NetworkAccess {
 public:
  virtual ~NetworkAccess() = default;
  // As plain numbers (exports, lnt::Policy); nullopt when it cannot give them now.
  virtual std::optional<AgentNetworks> networks() const = 0;
  // Read only those networks from a file save() wrote (no optimiser, no replay buffer); false
  // when the file holds none it can read.
  virtual bool load_networks(const std::string& path) = 0;
};

// A thread that may take on parts of update() while it is otherwise idle.
class WorkSharing {
 public:
  virtual ~WorkSharing() = default;
  // nullptr: none. The agent's numbers must not depend on whether it does.
  virtual void share_work(WorkShare* work) = 0;
};

// What one update costs, counted from the networks, K and the batch.
class UpdateCost {
 public:
  virtual ~UpdateCost() = default;
  // FLOPs of one update() that takes a gradient step (two per multiply-add; a backward pass
  // costs two forward ones).
  virtual double update_flops() const = 0;
};

// Copies of an agent that act (and give its critic values) while the agent learns on another thread:
// the real-time loop's actor thread acts with one while the learner thread brings the other up to date.
class ActingCopies {
 public:
  virtual ~ActingCopies() = default;
  // A new agent that acts and gives critic values as this one does now, its exploration drawn from
  // `seed`. It keeps no replay buffer and never learns: publish() brings it up to date.
  virtual std::unique_ptr<Agent> acting_copy(uint64_t seed) const = 0;
  // Copy into `copy` (made by acting_copy()) what act() and the critic values read now: the
  // networks, and whether act() still answers with the warm-up's random actions.
  virtual void publish(Agent& copy) const = 0;
};

// The FLOPs of one of the agent's updates (UpdateCost), 0 when it does not say.
inline double update_flops_of(const Agent& agent) {
  const UpdateCost* cost = facet<UpdateCost>(agent);
  return cost ? cost->update_flops() : 0.0;
}

// The agent's best actions for n observations (BatchedPolicy), or, for an agent
// without that facet, act() with explore off for each of them.
inline void best_actions(Agent& agent, const Space& action_space, std::span<const float> observations,
                         std::span<float> actions) {
  if (BatchedPolicy* batched = facet<BatchedPolicy>(agent); batched && batched->act_batch(observations, actions))
    return;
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
