// A run's learnt abort test outside training: lnt::AbortMonitor answers
// should_abort(observation, action) with the reset critics, the abort rule and
// Q_min of a Leave No Trace run, the reset critics' test its trainer makes
// before every forward action (a failure critic, if the run had one, is not
// part of it). Loaded from a run folder or an export, evaluated by hand.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "lnt/core/abort_rule.hpp"
#include "lnt/core/agent_networks.hpp"

namespace lnt {

class AbortMonitor {
 public:
  // `path`: a run folder of Leave No Trace (it has a reset agent) or an export of one.
  static AbortMonitor load(const std::string& path);
  AbortMonitor(AgentNetworks reset_networks, AbortRule rule, double q_min);

  // True when the reset critics veto `action` at `observation`: under the abort
  // rule their values are below Q_min. Throws std::invalid_argument for an
  // observation or action of the wrong size, or a discrete action out of range.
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
