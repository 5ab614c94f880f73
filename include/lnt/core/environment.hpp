// The environment interface: what a task must provide to be trained with
// Leave No Trace. A user's own environment derives from lnt::Environment.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "lnt/core/space.hpp"

namespace lnt {

// The explicit outcome of one environment step. There is no single `done`:
// a terminal state and "back in the reset set" are different things, and time
// limits (truncations) belong to the trainer, which ends phases after T steps.
struct StepResult {
  double reward = 0.0;        // Forward task reward r_f(s, a).
  double reset_reward = 0.0;  // Reset task reward r_r(s, a), in [-1, 0] by convention.
  bool terminated = false;    // s' is terminal: the system cannot go on without a hard reset.
  bool reset_done = false;    // s' is in S_reset (the reset agent's goal).
  bool irreversible = false;  // Ground truth, for metrics only: s' cannot be undone.
  bool success = false;       // Ground truth, for metrics only: the forward task is achieved at s'.
  // An observable failure at s', in [0, 1], that an agent may learn from (a
  // fall, a pit, a lost puck, a hole); 0 where the task has none. Unlike
  // `irreversible`, which only the metrics read, the failure critic trains on it.
  double cost = 0.0;
  // Set when the step could not be simulated (a diverging simulation, say):
  // a fixed description. The trainer stores nothing of such a step, counts
  // it, logs it and answers with a hard reset.
  const char* failure = nullptr;
};

// A (possibly stateful, single-threaded) environment. The trainer owns the
// observation buffers; the environment writes observation_space().flat_size()
// floats into them.
class Environment {
 public:
  virtual ~Environment() = default;

  // The space observations live in (a box; discrete states are one-hot encoded).
  virtual const Space& observation_space() const = 0;
  // The space actions live in.
  virtual const Space& action_space() const = 0;
  // Put the system in an initial state drawn with `seed`; write its observation.
  virtual void reset(uint64_t seed, std::span<float> observation) = 0;
  // Apply `action`; write the next observation and return the outcome.
  virtual StepResult step(const Action& action, std::span<float> observation) = 0;

  // The complete state of the system, for checkpoints; empty when the
  // environment cannot save it (its runs then cannot be resumed).
  virtual std::vector<double> save_state() const { return {}; }
  // Restore what save_state() returned.
  virtual void load_state(const std::vector<double>& /*state*/) {}
};

}  // namespace lnt
