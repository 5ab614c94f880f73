// Where the training loop's time goes, while a profile is attached
// (Trainer::profile), and the stopwatch that adds a scope's seconds to one of
// its slots.
#pragma once

#include <cstdint>

#include "lnt/core/clock.hpp"

namespace lnt {

// Where the training loop's time goes, in seconds, while a profile is attached
// (Trainer::profile). The calling thread's time is env + act + query +
// main_update + idle + the loop's own bookkeeping.
struct TrainerProfile {
  double env = 0.0;             // Environment steps and resets.
  double act = 0.0;             // Both agents choosing actions.
  double query = 0.0;           // Reset-critic and failure-critic values for the abort rules.
  double forward_update = 0.0;  // The forward agent's update() calls, on whichever thread.
  double reset_update = 0.0;    // The reset agent's update() calls, on whichever thread.
  double failure_update = 0.0;  // The failure estimator's update() calls (on the calling thread).
  double main_update = 0.0;     // The updates run on the calling thread, whole (the failure estimator's too).
  double main_waiting = 0.0;    //   of which waiting for the parts the other thread took on.
  double idle = 0.0;            // The calling thread on the other thread's update, before its own or after:
  double helping = 0.0;         //   of which running parts of it.
  double worker_busy = 0.0;     // The other thread running updates or their parts, waits excluded.
  int64_t forward_updates = 0;  // update() calls that took a gradient step.
  int64_t reset_updates = 0;
  int64_t failure_updates = 0;  // The failure estimator's update() calls that took a gradient step.
};

// Adds the seconds of its scope to *slot, when there is a slot.
class Stopwatch {
 public:
  explicit Stopwatch(double* slot) : slot_(slot), start_(slot ? Clock::now() : Clock::time_point{}) {}
  ~Stopwatch() {
    if (slot_) *slot_ += seconds_since(start_);
  }
  Stopwatch(const Stopwatch&) = delete;
  Stopwatch& operator=(const Stopwatch&) = delete;

 private:
  double* slot_;
  Clock::time_point start_;
};

// The slot of `field` in `profile`, or nullptr when no profile is attached.
inline double* profile_slot(TrainerProfile* profile, double TrainerProfile::*field) {
  return profile ? &(profile->*field) : nullptr;
}

// Seconds the failure estimator took on the calling thread (observe, update).
inline void add_failure_seconds(TrainerProfile& profile, double seconds) {
  profile.failure_update += seconds;
  profile.main_update += seconds;
}

}  // namespace lnt
