// The C++ core of lnt's Python package (lnt._lnt): training with the GIL
// released, lnt's environments, Python environments, trained policies.
#include "module.hpp"

namespace lnt::python {

std::optional<py::error_already_set>& kept_python_error() {
  static std::optional<py::error_already_set> kept;
  return kept;
}

}  // namespace lnt::python

PYBIND11_MODULE(_lnt, m) {
  using namespace lnt::python;
  m.doc() = "lnt's C++ core: Leave No Trace training, environments and trained policies";
  py::register_exception<lnt::UserError>(m, "UserError", PyExc_ValueError);
  bind_environments(m);
  bind_training(m);
  bind_policies(m);
}
