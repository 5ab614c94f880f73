// The C++ core of lnt's Python package (lnt._lnt): training with the GIL
// released, lnt's environments, Python environments, trained policies.
#include "module.hpp"

namespace lnt::python {

std::optional<py::error_already_set>& kept_python_error() {
  // never destroyed: it must not release a Python object after the interpreter is gone
  static auto* kept = new std::optional<py::error_already_set>();
  return *kept;
}

}  // namespace lnt::python

PYBIND11_MODULE(_lnt, m) {
  using namespace lnt::python;
  m.doc() = "lnt's C++ core: Leave No Trace training, environments and trained policies";
  py::register_exception<lnt::UserError>(m, "UserError", PyExc_ValueError);
  py::register_exception<lnt::EnvironmentError>(m, "EnvironmentError", PyExc_RuntimeError);
  // a Python environment's exception comes out as it was raised, traceback included
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const PythonError& e) {
      std::optional<py::error_already_set>& kept = kept_python_error();
      if (kept) {
        kept->restore();
        kept.reset();
      } else {
        PyErr_SetString(PyExc_RuntimeError, e.what());
      }
    }
  });
  bind_environments(m);
  bind_callbacks(m);
  bind_training(m);
  bind_policies(m);
  bind_safety_wrapper(m);
  bind_tools(m);
}
