// The guard on every value an environment step hands to learning: the
// observation, the forward reward and the reset reward must be finite.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "lnt/core/environment.hpp"
#include "lnt/core/fields.hpp"

namespace lnt {

// What a step whose values are not finite does (run.non_finite).
enum class NonFinitePolicy {
  stop,                // The run ends, failed, with a message naming the field, its index and the env step.
  simulation_failure,  // Counted and logged as a simulation failure: nothing of the step is stored; a hard reset.
};

inline const Choices<NonFinitePolicy> kNonFinitePolicies{{"stop", NonFinitePolicy::stop},
                                                         {"simulation_failure", NonFinitePolicy::simulation_failure}};

// The first value of a step that is not finite.
struct NonFiniteValue {
  const char* field;  // "observation", "reward" or "reset_reward".
  int64_t index;      // The observation's entry; 0 for the rewards.
  double value;
  // A fixed description, for StepResult::failure ("the environment returned a non-finite observation").
  const char* failure() const;
  // "observation[3] is nan".
  std::string describe() const;
};

// The first value of `result` and `observation` that is not finite, if any.
std::optional<NonFiniteValue> non_finite_value(const StepResult& result, std::span<const float> observation);

}  // namespace lnt
