// The C++ core of lnt's Python package (lnt._lnt): training with the GIL
// released, lnt's environments, Python environments, trained policies.
#include "module.hpp"

PYBIND11_MODULE(_lnt, m) {
  using namespace lnt::python;
  // a config's env.python ("package.module:Factory") is imported by this interpreter
  lnt::set_python_env_importer(import_python_env);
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
