// Python environments named by import path (python_envs.hpp): the importer the process installed, and
// the rule of what may be imported.
#include "lnt/envs/python_envs.hpp"

#include <cstdlib>
#include <sstream>

#include "lnt/core/plugins.hpp"
#include "lnt/envs/registry.hpp"

namespace lnt {

namespace {

PythonEnvImporter& importer() {
  static PythonEnvImporter installed;
  return installed;
}

// Whether LNT_PYTHON_ENVS names `import_path`.
bool named_in_environment(const std::string& import_path) {
  const char* list = std::getenv("LNT_PYTHON_ENVS");
  if (!list) return false;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');)
    if (item == import_path) return true;
  return false;
}

void name_in_environment(const std::string& import_path) {
  if (named_in_environment(import_path)) return;
  const char* list = std::getenv("LNT_PYTHON_ENVS");
  const std::string value = list && *list ? std::string(list) + "," + import_path : import_path;
  setenv("LNT_PYTHON_ENVS", value.c_str(), 1);
}

thread_local int reading_run_folder = 0;

}  // namespace

ReadingRunFolder::ReadingRunFolder() { ++reading_run_folder; }
ReadingRunFolder::~ReadingRunFolder() { --reading_run_folder; }
bool ReadingRunFolder::active() { return reading_run_folder > 0; }

void set_python_env_importer(PythonEnvImporter installed) { importer() = std::move(installed); }
bool has_python_env_importer() { return static_cast<bool>(importer()); }

const std::string& require_python_env(const std::string& import_path, bool from_run_folder) {
  if (const EnvSpec* spec = EnvRegistry::global().find(import_path)) return spec->name;
  if (from_run_folder && !named_in_environment(import_path) && !recorded_plugins_trusted())
    throw UntrustedPluginError("the run folder's config names Python code (env.python = \"" + import_path +
                               "\"), which is imported only when named or trusted: LNT_PYTHON_ENVS=" + import_path +
                               ", or --trust-plugins (LNT_TRUST_PLUGINS=1) runs it");
  if (!importer())
    throw UserError("env.python = \"" + import_path +
                    "\" names a Python environment, and this program has no Python: the lnt binary and the "
                    "Python module lnt import it");
  importer()(import_path);
  name_in_environment(import_path);
  return EnvRegistry::global().get(import_path).name;
}

}  // namespace lnt
