// lnt.train and lnt.resume: a run (of a config file, or of a dict as TOML text) in C++ with the GIL released, stopped
// cleanly (checkpoint and summary written) when Python has a signal to handle (Ctrl-C), which is then raised. A Python
// environment's exception is raised as it was (after the run folder's summary is written), a value it returned that is
// not finite as lnt.EnvironmentError; a Ctrl-C that arrives inside a Python environment's call is raised from there,
// the run keeping its last periodic checkpoint. Python callbacks (callbacks.hpp) are called as C++
// ones; one that raises ends the run, failed, and its exception is raised as it was.
#include "callbacks.hpp"
#include "module.hpp"

#include <nlohmann/json.hpp>

namespace lnt::python {

namespace {

// What a run is made from: a config file, or the TOML text of a config given as a dict.
struct ConfigSource {
  std::string file;
  std::string text;  // When given, the config; `file` names it in messages.
  ExperimentConfig load(const std::vector<std::string>& overrides) const {
    return text.empty() ? load_config(file, overrides) : parse_config(text, overrides, file);
  }
};

// (run folder, summary.json's text) of a new run of `config` with `overrides`, or of the
// run in `resume_dir` continued.
py::tuple run(const ConfigSource& config, const std::vector<std::string>& overrides, const std::string& resume_dir,
              bool progress, bool plots, bool overwrite, const py::list& callbacks) {
  std::optional<py::error_already_set> signal_error;
  RunOptions options;
  options.callbacks = python_callbacks(callbacks);
  options.progress = progress;
  options.plots = plots;
  options.plots_when_stopped = plots;
  options.overwrite = overwrite;
  // Python's own signal handlers run here, in this (the main) thread: Ctrl-C stops the run
  options.should_stop = [&signal_error] {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    signal_error.emplace();  // the KeyboardInterrupt, raised once the run is saved
    return true;
  };
  RunResult result;
  {
    py::gil_scoped_release release;  // a PythonError from the environment is raised as it was (module.cpp)
    try {
      result =
          resume_dir.empty() ? train_run(config.load(overrides), options) : resume_run(resume_dir, overrides, options);
    } catch (const UserError&) {
      // a Python environment that raised in the check before training: its own exception, traceback and all
      py::gil_scoped_acquire gil;
      if (kept_python_error()) throw PythonError("the environment raised");
      throw;
    }
  }
  if (signal_error) throw std::move(*signal_error);
  // the environment failed; the run folder and its summary are written: its exception is raised on
  if (result.environment_failure) std::rethrow_exception(result.environment_failure);
  if (result.callback_failure) std::rethrow_exception(result.callback_failure);  // a callback's, as it was
  return py::make_tuple(result.folder.string(), nlohmann::json(result.summary).dump(), result.ok);
}

}  // namespace

void bind_training(py::module_& m) {
  m.def(
      "train",
      [](const std::string& config, const std::vector<std::string>& overrides, bool progress, bool plots,
         bool overwrite, const py::list& callbacks, const std::string& config_text) {
        return run(ConfigSource{config, config_text}, overrides, "", progress, plots, overwrite, callbacks);
      },
      py::arg("config"), py::arg("overrides"), py::arg("progress"), py::arg("plots"), py::arg("overwrite"),
      py::arg("callbacks") = py::list(), py::arg("config_text") = "");
  m.def(
      "resume",
      [](const std::string& run_dir, const std::vector<std::string>& overrides, bool progress, bool plots,
         const py::list& callbacks) { return run({}, overrides, run_dir, progress, plots, false, callbacks); },
      py::arg("run_dir"), py::arg("overrides"), py::arg("progress"), py::arg("plots"),
      py::arg("callbacks") = py::list());
  m.def("load_plugin", &load_plugin, py::arg("path"));
  m.def("load_plugins_from_environment", &load_plugins_from_environment);
  m.def("trust_recorded_plugins", &trust_recorded_plugins, py::arg("trust"));
  m.def(
      "set_share_dir", [](const std::string& dir) { set_package_share_dir(dir); }, py::arg("dir"),
      "Where the plot script lnt_plot.py is (the package's own copy).");
  m.def(
      "check_environment",
      [](const std::string& name, int64_t steps) {
        CheckOptions options;
        options.steps = steps;
        std::vector<std::string> problems;
        {
          py::gil_scoped_release release;  // a Python environment takes the GIL for each call
          problems = check_environment(EnvRegistry::global().get(name), options);
        }
        kept_python_error().reset();  // an exception it raised is among the problems, in words
        return problems;
      },
      py::arg("name"), py::arg("steps"));
}

}  // namespace lnt::python
