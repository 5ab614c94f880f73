// lnt.Policy and lnt.AbortMonitor: lnt::Policy and lnt::AbortMonitor for numpy arrays; a policy acts
// on one observation or on a batch of them.
#include "module.hpp"

namespace lnt::python {

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

FloatArray float_input(const py::handle& value, const char* what) {
  auto a = FloatArray::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::value_error(std::string("the ") + what + " must be an array of numbers");
  }
  return a;
}

std::vector<float> floats(const py::handle& value) {
  const FloatArray a = float_input(value, "observation");
  return std::vector<float>(a.data(), a.data() + a.size());
}

// The policy's actions: one observation (1-d) gives one action; a batch (2-d, an observation a row)
// gives an array of them, a row each (box), or of their indices (discrete).
py::object act(const Policy& policy, const py::handle& value) {
  const FloatArray a = float_input(value, "observation");
  if (a.ndim() <= 1) return action_object(policy.act(std::span<const float>(a.data(), a.size())));
  const int64_t size = policy.observation_space().flat_size();
  if (a.ndim() != 2 || a.shape(1) != size)
    throw py::value_error("a batch of observations must be 2-d, one of " + std::to_string(size) +
                          " numbers a row; got " + std::to_string(a.ndim()) + "-d");
  const py::ssize_t rows = a.shape(0);
  const Space& space = policy.action_space();
  Action action = Action::for_space(space);
  if (space.kind == Space::Kind::discrete) {
    py::array_t<int64_t> out(rows);
    auto o = out.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < rows; ++i) {
      policy.act(std::span<const float>(a.data(i, 0), static_cast<size_t>(size)), action);
      o(i) = action.index;
    }
    return out;
  }
  const py::ssize_t width = static_cast<py::ssize_t>(space.flat_size());
  py::array_t<float> out({rows, width});
  auto o = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i) {
    policy.act(std::span<const float>(a.data(i, 0), static_cast<size_t>(size)), action);
    for (py::ssize_t j = 0; j < width; ++j) o(i, j) = action.values[static_cast<size_t>(j)];
  }
  return out;
}

}  // namespace

void bind_policies(py::module_& m) {
  py::class_<Policy>(m, "Policy")
      .def_static("load", &Policy::load, py::arg("path"), py::arg("agent") = "forward")
      .def("act", &act, py::arg("observation"),
           "The deterministic action at one observation (1-d), or the actions at a batch (2-d, a row each).");
  py::class_<AbortMonitor>(m, "AbortMonitor")
      .def_static("load", &AbortMonitor::load, py::arg("path"))
      .def(
          "should_abort",
          [](const AbortMonitor& a, const py::handle& obs, const py::handle& action) {
            Action act = Action::for_space(a.networks().action_space);
            read_action(a.networks().action_space, action, act);
            return a.should_abort(floats(obs), act);
          },
          py::arg("observation"), py::arg("action"))
      .def(
          "q_values",
          [](const AbortMonitor& a, const py::handle& obs, const py::handle& action) {
            Action act = Action::for_space(a.networks().action_space);
            read_action(a.networks().action_space, action, act);
            const std::vector<float> q = a.q_values(floats(obs), act);
            return float_array(q);
          },
          py::arg("observation"), py::arg("action"))
      .def_property_readonly("rule", [](const AbortMonitor& a) { return to_string(a.rule()); })
      .def_property_readonly("q_min", &AbortMonitor::q_min)
      .def_property_readonly("ensemble_size", &AbortMonitor::ensemble_size);
}

}  // namespace lnt::python
