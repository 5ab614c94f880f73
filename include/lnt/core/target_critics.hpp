// An optional facet of agents with target networks: the K target critics'
// values Q'_k(s, a). The paper's protocol (lnt.protocol = "paper") reads its
// early-abort veto from them, as the paper's public code reads its target
// network; lnt's own protocol reads the online critics (Agent::q_values).
#pragma once

#include <span>

#include "lnt/core/space.hpp"

namespace lnt {

class TargetCritics {
 public:
  virtual ~TargetCritics() = default;
  // Write the K target critic values Q'_k(observation, action) into `values` (size K).
  virtual void target_q_values(std::span<const float> observation, const Action& action, std::span<float> values) = 0;
};

}  // namespace lnt
