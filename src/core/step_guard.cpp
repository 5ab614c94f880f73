// The step guard: finding a value that is not finite and saying which.
#include "lnt/core/step_guard.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

namespace lnt {

const char* NonFiniteValue::failure() const {
  if (std::strcmp(field, "reward") == 0) return "the environment returned a non-finite reward";
  if (std::strcmp(field, "reset_reward") == 0) return "the environment returned a non-finite reset reward";
  return "the environment returned a non-finite observation";
}

std::string NonFiniteValue::describe() const {
  std::ostringstream out;
  out << field;
  if (std::strcmp(field, "observation") == 0) out << '[' << index << ']';
  out << " is " << value;
  return out.str();
}

std::optional<NonFiniteValue> non_finite_value(const StepResult& result, std::span<const float> observation) {
  for (size_t i = 0; i < observation.size(); ++i)
    if (!std::isfinite(observation[i])) return NonFiniteValue{"observation", static_cast<int64_t>(i), observation[i]};
  if (!std::isfinite(result.reward)) return NonFiniteValue{"reward", 0, result.reward};
  if (!std::isfinite(result.reset_reward)) return NonFiniteValue{"reset_reward", 0, result.reset_reward};
  return std::nullopt;
}

}  // namespace lnt
