// Environments written in Python, named in a config by import path: env.python = "package.module:Factory"
// (the factory's attributes give its horizon and reset rewards, its keyword arguments its parameters). The
// process's Python imports them: the lnt binary's embedded interpreter, or the Python module's, each of which
// installs its importer here. A config that names Python code is code: as a plugin's (core/plugins.hpp), an
// import path is imported where the user named it for this command (a config file it was given, or
// LNT_PYTHON_ENVS, a comma-separated list), or where recorded plugins are trusted (--trust-plugins,
// LNT_TRUST_PLUGINS=1); a run folder's own config.toml (resume, eval, export, render) names none by itself.
#pragma once

#include <functional>
#include <string>

namespace lnt {

// Imports "package.module:Factory" and registers its environment under that very name.
using PythonEnvImporter = std::function<void(const std::string& import_path)>;
void set_python_env_importer(PythonEnvImporter importer);
bool has_python_env_importer();

// The registered name of env.python's environment, imported first if it is not registered yet.
// `from_run_folder`: the config is a run folder's record, which names no code by itself. Throws
// UntrustedPluginError for an import the user did not name or trust, UserError when this process has no
// Python, and the importer's errors. A path imported is added to LNT_PYTHON_ENVS, so that the processes
// this one starts (a sweep's runs, Slurm tasks) import it too.
const std::string& require_python_env(const std::string& import_path, bool from_run_folder);

// While one is alive on this thread, the configs read are a run folder's record (resume, a trained run's
// loader), which names no code by itself.
class ReadingRunFolder {
 public:
  ReadingRunFolder();
  ~ReadingRunFolder();
  ReadingRunFolder(const ReadingRunFolder&) = delete;
  ReadingRunFolder& operator=(const ReadingRunFolder&) = delete;
  static bool active();
};

}  // namespace lnt
