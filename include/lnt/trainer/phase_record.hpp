// What one phase of the loop did, forward or reset: where it began, how many
// steps it took, how it ended, what the reset critics said of it, and a few
// of the task's state variables where it ended. Each run writes one row per
// phase to phases.csv (run/phase_csv.hpp); docs/experiments.md explains them.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>

#include "lnt/core/state_variables.hpp"

namespace lnt {

// How a phase ended.
enum class PhaseOutcome {
  horizon,             // forward: all T steps ran.
  aborted,             // forward: a proposed action was vetoed (an early abort).
  terminated,          // a terminal state was reached.
  reached,             // reset: the reset set was reached (after at least one step).
  already_there,       // reset (lnt protocol only): it began in the reset set and took no step.
  failed,              // reset: T steps without reaching the reset set, ending in a reversible state.
  fell,                // reset: T steps without reaching the reset set, ending in an irreversible state
                       // (began_fallen tells a fall during the phase from one before it).
  handed_back,         // reset: the forward agent took over (lnt.hand_back).
  gave_up,             // reset: ended early, lnt.give_up_after steps in a row in irreversible states.
  simulation_failure,  // a step could not be simulated.
};

// The outcome's name in phases.csv.
const char* to_string(PhaseOutcome outcome);

// The K reset critics' values at one (s, a): mean, lowest and highest (NaN: not asked).
struct QSpread {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  static QSpread of(std::span<const float> values);
};

struct PhaseRecord {
  bool ran = false;        // False for a phase that did not happen (no reset phase after this episode).
  int64_t start_step = 0;  // Env steps before the phase began (cumulative, both phases).
  int64_t steps = 0;       // Env steps the phase took.
  PhaseOutcome outcome = PhaseOutcome::horizon;
  int64_t attempt = 0;        // reset: 1 for the first phase since the last success or hard reset, 2 next...
  bool began_fallen = false;  // It began in an irreversible state (fallen, in the pit).
  bool fell = false;          // It entered an irreversible state.
  QSpread q_first;            // The reset critics at its first state and first action (forward: proposed).
  QSpread q_veto;             // forward: the reset critics at the vetoed action.
  // reset: sum_t gamma^t r_r over its steps, the reward the reset critics learn (the terminal value included).
  double discounted_reset_return = std::numeric_limits<double>::quiet_NaN();
  std::array<double, kMaxStateVariables> end_state{};  // The task's state variables where it ended (or was vetoed).
  int64_t end_state_size = 0;
};

}  // namespace lnt
