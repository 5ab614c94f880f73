// What the parts of lnt's Python module share: pybind11, lnt, and how an
// exception raised by a Python environment inside a run is carried out of it.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <lnt/lnt.hpp>

namespace lnt::python {

namespace py = pybind11;

// Thrown through lnt's C++ code when a Python call inside a run raised; the Python
// exception itself, traceback included, is kept until the binding raises it again.
struct PythonError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The Python exception kept by guarded(), if any (call with the GIL).
std::optional<py::error_already_set>& kept_python_error();

// Run `call` (GIL held); a Python exception it raises is kept and thrown on as PythonError.
template <class Call>
void guarded(Call&& call) {
  try {
    call();
  } catch (py::error_already_set& e) {
    const std::string what = e.what();
    kept_python_error() = std::move(e);
    throw PythonError(what);
  }
}

// Numbers as a new numpy float32 array (a copy).
inline py::array_t<float> float_array(std::span<const float> values) {
  return py::array_t<float>(static_cast<py::ssize_t>(values.size()), values.data());
}
// An action as Python sees it: an int for a discrete one (it has no values), else an array of its values.
inline py::object action_object(const Action& action) {
  if (action.values.empty()) return py::int_(action.index);
  return float_array(action.values);
}
// A step's info dict, as Env.step gives it: reset_reward, reset_done, irreversible, cost, success
// (and simulation_failure, when the step failed).
py::dict info_dict(const StepResult& r);
// An lnt::Space as the dict lnt/__init__.py makes a space of: {"kind": "discrete", "n"} or {"kind": "box", "low",
// "high"}.
py::dict space_dict(const Space& s);
// A Gymnasium space (Discrete: n; Box: low and high) as an lnt::Space.
Space space_from_python(const py::handle& space, const std::string& what);
// A Python action (an integer, or an array of the box's size) into `action`; ValueError otherwise.
void read_action(const Space& space, const py::handle& value, Action& action);
// Add a Python environment factory to lnt's registry.
// (`parameters`: the factory's keyword arguments, given from [env]; python_env.cpp.)
void register_env(const std::string& name, py::object factory, int64_t horizon, py::list reset_rewards,
                  const std::string& description, bool starts_in_reset_set, std::vector<EnvParameter> parameters = {});
// Import env.python's "package.module:Factory" and register it under that name: its attributes horizon
// (required), reset_rewards, description and starts_in_reset_set, its keyword arguments the parameters.
void import_python_env(const std::string& path);

void bind_environments(py::module_& m);
void bind_training(py::module_& m);
void bind_callbacks(py::module_& m);
void bind_policies(py::module_& m);
void bind_safety_wrapper(py::module_& m);
void bind_tools(py::module_& m);

}  // namespace lnt::python
