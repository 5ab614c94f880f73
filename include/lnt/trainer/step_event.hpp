// One env step as the trainer took it, for a listener that looks at every
// step (a run's callbacks, run/callbacks.hpp).
#pragma once

#include <cstdint>
#include <span>

#include "lnt/core/environment.hpp"

namespace lnt {

struct StepEvent {
  int64_t env_step = 0;                     // 1-based, over the whole run (a resumed run's earlier steps included).
  int64_t episode = 0;                      // The forward episode the step belongs to (1-based).
  const char* phase = "forward";            // "forward" or "reset": the agent in control.
  std::span<const float> observation;       // Before the step.
  std::span<const float> next_observation;  // After it (not to be read when result->failure is set).
  const Action* action = nullptr;           // The action taken.
  const StepResult* result = nullptr;       // What the environment answered (or the failure, if it failed).
};

}  // namespace lnt
