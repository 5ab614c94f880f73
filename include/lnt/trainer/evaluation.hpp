// Deployed evaluation: the current forward policy run greedily from the
// initial state, without learning, on an environment of its own.
#pragma once

#include <cstdint>

#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"

namespace lnt {

// Averages over the evaluation episodes.
struct EvalResult {
  int64_t episodes = 0;
  double mean_return = 0.0;       // Mean sum of r_f per episode.
  double success_rate = 0.0;      // Fraction of episodes that reached task success at some step.
  double irreversible_rate = 0.0; // Fraction of episodes that entered an irreversible state.
};

// Run `episodes` greedy episodes of at most `horizon` steps; the agent does not learn.
EvalResult evaluate(Environment& env, Agent& agent, int64_t horizon, int64_t episodes, uint64_t seed);

}  // namespace lnt
