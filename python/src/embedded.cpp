// The lnt binary's Python: an interpreter started the first time a config names a Python environment
// (env.python), with the current folder first on its path, as python3 has it; every call into it then takes
// the GIL on whichever thread it runs, as the Python module's calls do.
#include <pybind11/embed.h>

#include "embedded.hpp"
#include "module.hpp"

namespace lnt::python {

void install_embedded_python() {
  set_python_env_importer([](const std::string& path) {
    if (!Py_IsInitialized()) {
      py::initialize_interpreter(/*init_signal_handlers=*/false);
      py::module_::import("sys").attr("path").attr("insert")(0, "");
      PyEval_SaveThread();  // never finalised: the registry keeps its factories for the process's life
    }
    import_python_env(path);
  });
}

}  // namespace lnt::python
