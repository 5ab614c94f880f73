// lnt.Policy and lnt.AbortMonitor: lnt::Policy and lnt::AbortMonitor for numpy arrays.
#include "module.hpp"

namespace lnt::python {

namespace {

std::vector<float> floats(const py::handle& value) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw py::value_error("the observation must be an array of numbers");
  }
  return std::vector<float>(a.data(), a.data() + a.size());
}

}  // namespace

void bind_policies(py::module_& m) {
  py::class_<Policy>(m, "Policy")
      .def_static("load", &Policy::load, py::arg("path"), py::arg("agent") = "forward")
      .def(
          "act", [](const Policy& p, const py::handle& obs) { return action_object(p.act(floats(obs))); },
          py::arg("observation"));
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
