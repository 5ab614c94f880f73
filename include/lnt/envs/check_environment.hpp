// The conformance checks of an environment, as a library function: what the
// trainer relies on, checked on a registered spec and reported in words. The
// test suite runs it over every registered environment; `lnt check-env NAME`
// and a user's own code can run it on theirs before training.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lnt/envs/registry.hpp"

namespace lnt {

// How hard the checks look.
struct CheckOptions {
  int64_t steps = 10000;  // Random steps per reset reward (a reset every 100 steps and at terminal states).
  uint64_t seed = 3;      // Seed of the random actions.
};

// Checks `spec` and returns each failure in words (empty: it conforms):
// - the observation: reset and step write exactly observation_space().flat_size()
//   floats, each finite and inside the space's bounds;
// - determinism: two instances reset with the same seed and given the same
//   actions follow the same trajectory;
// - the forward reward is finite and within [reward_low, reward_high];
// - for every reset reward the spec declares: it stays within [its lowest, 0],
//   reset_done comes only with a reset reward above its done_above, and (when
//   the spec says it starts in the reset set) a first idle step is in the
//   reset set, at a reset reward no lower (by 0.01) than any seen outside the
//   reset set (a randomised start in the set passes; a reward that pays more
//   away from the goal does not);
// - no step of the random rollout is a simulation failure;
// - save_state/load_state round-trip: a restored instance continues exactly
//   as the saved one did (skipped when save_state is empty);
// - the scripted fall, if any, reaches an irreversible state outside the reset
//   set, and random actions after it earn no more forward reward per step than
//   idling at the start (a fall ends the forward task: no pit that pays);
// - the scripted goal, if any, is outside the reset set and pays more forward
//   reward than idling at the start.
std::vector<std::string> check_environment(const EnvSpec& spec, const CheckOptions& options = {});

}  // namespace lnt
