// An optional facet of environments: a few named state variables of the task
// (x and forward speed for the cliff tasks, the torso's height for the hopper),
// written into the phase records where a phase ended or a forward action was
// vetoed. The trainer finds it at run time; an environment without it records none.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace lnt {

// At most this many state variables go into a phase record.
inline constexpr std::size_t kMaxStateVariables = 6;

class StateVariables {
 public:
  virtual ~StateVariables() = default;
  // The variables' names, at most kMaxStateVariables of them (CSV column names: letters, digits, '_').
  virtual const std::vector<std::string>& state_variable_names() const = 0;
  // Their values in the current state, one per name.
  virtual void state_variables(std::span<double> values) const = 0;
};

}  // namespace lnt
