// A trained agent's deterministic policy outside training: lnt::Policy answers
// act(observation) with a run's forward (or reset) agent, loaded from a run
// folder's latest checkpoint or a folder `lnt export` wrote, without optimisers
// or replay buffers, and evaluated by hand (no LibTorch call).
#pragma once

#include <span>
#include <string>

#include "lnt/core/agent_networks.hpp"

namespace lnt {

class Policy {
 public:
  // `path`: a run folder or an export folder; `agent`: "forward" or "reset".
  // Throws UserError naming what is missing or damaged.
  static Policy load(const std::string& path, const std::string& agent = "forward");
  explicit Policy(AgentNetworks networks);

  // The deterministic action at `observation` (sized for action_space()); throws
  // std::invalid_argument for an observation of the wrong size.
  void act(std::span<const float> observation, Action& action) const;
  Action act(std::span<const float> observation) const;

  const Space& observation_space() const { return networks_.observation_space; }
  const Space& action_space() const { return networks_.action_space; }
  const AgentNetworks& networks() const { return networks_; }

 private:
  AgentNetworks networks_;
};

}  // namespace lnt
