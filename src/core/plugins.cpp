// Loading plugins with dlopen, and the run folder's list of them.
#include "lnt/core/plugins.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lnt/core/error.hpp"

namespace lnt {

namespace {

std::vector<std::string>& plugins() {
  static std::vector<std::string> loaded;
  return loaded;
}

bool& trusted() {
  static bool trust = false;
  return trust;
}

}  // namespace

const std::vector<std::string>& loaded_plugins() { return plugins(); }

void load_plugin(const std::string& path) {
  std::error_code error;
  const std::filesystem::path file = std::filesystem::canonical(path, error);
  if (error) throw UserError("plugin '" + path + "' cannot be found: " + error.message());
  for (const std::string& p : plugins())
    if (p == file.string()) return;
  // RTLD_GLOBAL: a plugin's own symbols are visible to the plugins loaded after it
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle) throw UserError("plugin '" + path + "' cannot be loaded: " + dlerror());
  using Entry = void (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, kPluginEntry));
  if (!entry) {
    dlclose(handle);
    throw UserError("plugin '" + path + "' has no function " + kPluginEntry + " (define it with LNT_PLUGIN)");
  }
  plugins().push_back(file.string());  // entered once, even if its registration fails part-way
  try {
    entry();
  } catch (const std::exception& e) {
    throw UserError("plugin '" + path + "': its registration failed: " + e.what());
  }
}

void load_plugins_from_environment() {
  const char* list = std::getenv("LNT_PLUGINS");
  if (!list) return;
  std::stringstream in(list);
  for (std::string path; std::getline(in, path, ':');)
    if (!path.empty()) load_plugin(path);
}

void record_plugins(const std::filesystem::path& run_folder) {
  if (plugins().empty()) {
    std::filesystem::remove(run_folder / kPluginsFile);  // an earlier run's, in a folder reused
    return;
  }
  std::ofstream out(run_folder / kPluginsFile, std::ios::trunc);
  for (const std::string& p : plugins()) out << p << "\n";
  out.close();
  if (!out) throw IoError("cannot write '" + (run_folder / kPluginsFile).string() + "'");
}

std::vector<std::string> recorded_plugins(const std::filesystem::path& folder) {
  std::vector<std::string> paths;
  std::ifstream in(folder / kPluginsFile);
  for (std::string path; std::getline(in, path);)
    if (!path.empty()) paths.push_back(path);
  return paths;
}

void trust_recorded_plugins(bool trust) { trusted() = trust; }

bool recorded_plugins_trusted() {
  const char* env = std::getenv("LNT_TRUST_PLUGINS");
  return trusted() || (env && std::string(env) == "1");
}

void load_recorded_plugins(const std::filesystem::path& run_folder) {
  for (const std::string& path : recorded_plugins(run_folder)) {
    std::error_code error;
    const std::string file = std::filesystem::weakly_canonical(path, error).string();
    const bool named = std::find(plugins().begin(), plugins().end(), file) != plugins().end();
    if (named) continue;
    if (!recorded_plugins_trusted())
      throw UntrustedPluginError("'" + run_folder.string() + "' records the plugin '" + path +
                                 "', and lnt runs a folder's code only when asked: name it with --plugin " + path +
                                 " (or LNT_PLUGINS), or trust this folder's plugins with --trust-plugins "
                                 "(or LNT_TRUST_PLUGINS=1)");
    load_plugin(path);
  }
}

}  // namespace lnt
