// Do-nothing baselines: what the zero action (idle) and uniform random actions
// score on a task, deployed as a forward policy is, with a 95% interval over
// episodes. A learning result counts only beside them: a forward policy that
// does not beat idle has not learned the task.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lnt/core/statistics.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/trainer/evaluation.hpp"

namespace lnt {

enum class BaselinePolicy {
  idle,    // The zero action (index 0 on a discrete space) at every step.
  random,  // Uniform actions in the action box (or over the discrete choices), seeded.
};

const char* to_string(BaselinePolicy policy);

struct BaselineReturn {
  BaselinePolicy policy = BaselinePolicy::idle;
  int64_t horizon = 0;   // Steps per episode at most.
  EvalResult eval;       // Means over the episodes.
  Estimate mean_return;  // The mean return with its 95% bootstrap interval over episodes.
};

// `policy` on the task `env` names, `episodes` episodes of its horizon
// (env.horizon, or the task's default), episode e from the initial state of
// seed + e, as a deployed evaluation runs them.
BaselineReturn baseline_return(const EnvConfig& env, BaselinePolicy policy, int64_t episodes, uint64_t seed = 0);

// The idle policy's deployed evaluation on `env` (a run's summary holds it beside the final evaluation).
EvalResult idle_evaluation(Environment& env, int64_t horizon, int64_t episodes, uint64_t seed);

// Whether a deployed return, given by the interval of its mean, beats idle:
// the interval's lower end is above the idle return.
inline bool beats_idle(const Estimate& deployed_return, double idle_return) {
  return deployed_return.low > idle_return;
}

}  // namespace lnt
