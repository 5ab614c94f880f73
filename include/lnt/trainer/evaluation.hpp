// Deployed evaluation: the current forward policy (or any fixed policy, the
// idle one say) run from the initial state, without learning, on an
// environment of its own.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"

namespace lnt {

// Averages over the evaluation episodes.
struct EvalResult {
  int64_t episodes = 0;
  double mean_return = 0.0;        // Mean sum of r_f per episode.
  double success_rate = 0.0;       // Fraction of episodes that reached task success at some step.
  double irreversible_rate = 0.0;  // Fraction of episodes that entered an irreversible state.
};

// A fixed policy: writes the action for an observation.
using PolicyFunction = std::function<void(std::span<const float> observation, Action& action)>;

// Run `episodes` episodes of at most `horizon` steps with `policy`, episode e
// from the initial state of seed + e; `returns`, if given, receives each
// episode's return.
EvalResult evaluate(Environment& env, const PolicyFunction& policy, int64_t horizon, int64_t episodes, uint64_t seed,
                    std::vector<double>* returns = nullptr);

// The same with the agent's greedy actions; the agent does not learn.
EvalResult evaluate(Environment& env, Agent& agent, int64_t horizon, int64_t episodes, uint64_t seed);

}  // namespace lnt
