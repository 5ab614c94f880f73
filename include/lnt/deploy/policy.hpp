// A trained agent outside training: lnt::Policy answers act(observation) with
// the deterministic policy of a run's forward (or reset) agent, and
// lnt::AbortMonitor answers should_abort(observation, action) with the run's
// reset critics, abort rule and Q_min, the test Leave No Trace's trainer makes
// before every forward action. Both load a run folder's latest checkpoint or a
// folder `lnt export` wrote, without optimisers or replay buffers, and evaluate
// the networks by hand (no LibTorch call).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "lnt/core/agent_networks.hpp"
#include "lnt/trainer/abort_rule.hpp"

namespace lnt {

class Policy {
 public:
  // `path`: a run folder or an export folder; `agent`: "forward" or "reset".
  // Throws UserError naming what is missing or damaged.
  static Policy load(const std::string& path, const std::string& agent = "forward");
  explicit Policy(AgentNetworks networks);

  // The deterministic action at `observation` (sized for action_space()).
  void act(std::span<const float> observation, Action& action) const;
  Action act(std::span<const float> observation) const;

  const Space& observation_space() const { return networks_.observation_space; }
  const Space& action_space() const { return networks_.action_space; }
  const AgentNetworks& networks() const { return networks_; }

 private:
  AgentNetworks networks_;
};

class AbortMonitor {
 public:
  // `path`: a run folder of Leave No Trace (it has a reset agent) or an export of one.
  static AbortMonitor load(const std::string& path);
  AbortMonitor(AgentNetworks reset_networks, AbortRule rule, double q_min);

  // True when the reset critics veto `action` at `observation`: under the abort
  // rule their values are below Q_min.
  bool should_abort(std::span<const float> observation, const Action& action) const;
  // The K reset critics' values Q_k(observation, action).
  std::vector<float> q_values(std::span<const float> observation, const Action& action) const;

  AbortRule rule() const { return rule_; }
  double q_min() const { return q_min_; }
  int64_t ensemble_size() const { return networks_.critics.members; }
  const AgentNetworks& networks() const { return networks_; }

 private:
  void check_inputs(std::span<const float> observation, const Action& action) const;

  AgentNetworks networks_;
  AbortRule rule_;
  double q_min_;
};

}  // namespace lnt
