// Plugins: shared libraries that add environments and algorithms to a running
// lnt. A plugin defines one function with LNT_PLUGIN, which registers them
// (EnvRegistry::global().add, AgentRegistry::global().add), and links no copy
// of lnt: it is built against lnt::plugin (headers only), and its calls into
// lnt resolve to the lnt binary that loads it (`lnt --plugin PATH.so`, or
// LNT_PLUGINS=A.so:B.so). A run folder records the plugins of its run
// (plugins.txt), so that --resume, eval, export and render can load them again:
// a folder is data, so its plugins load only where the user named them for this
// command, or said that recorded plugins are trusted (--trust-plugins,
// LNT_TRUST_PLUGINS=1, trust_recorded_plugins); reading tables, summaries and
// status loads none.
#pragma once

#include <filesystem>

#include <string>
#include <vector>
#include "lnt/core/error.hpp"

// The entry point of a plugin:  LNT_PLUGIN { lnt::EnvRegistry::global().add(spec); }
#define LNT_PLUGIN extern "C" __attribute__((visibility("default"))) void lnt_register_plugin()

namespace lnt {

// The symbol LNT_PLUGIN defines.
inline constexpr const char* kPluginEntry = "lnt_register_plugin";
// The run folder's file that lists its plugins, one absolute path a line.
inline constexpr const char* kPluginsFile = "plugins.txt";

// Load the plugin at `path` and call its entry point, once per file (a second
// call with the same file does nothing). Throws UserError naming the file when
// it cannot be loaded, has no entry point, or its registration throws.
void load_plugin(const std::string& path);
// Load each plugin of the colon-separated list in LNT_PLUGINS, if set.
void load_plugins_from_environment();
// The plugins loaded so far (absolute paths, in load order).
const std::vector<std::string>& loaded_plugins();
// Write the loaded plugins into `run_folder`'s plugins.txt (nothing without plugins).
void record_plugins(const std::filesystem::path& run_folder);
// The plugins `folder`'s plugins.txt lists (none without one), as written.
std::vector<std::string> recorded_plugins(const std::filesystem::path& folder);
// Whether plugins a folder records may be loaded without being named: trust_recorded_plugins(true)
// or LNT_TRUST_PLUGINS=1.
void trust_recorded_plugins(bool trust);
bool recorded_plugins_trusted();
// A folder records a plugin the user neither named nor trusts: the message says which, and how to allow it.
class UntrustedPluginError : public UserError {
 public:
  using UserError::UserError;
};
// Make sure the plugins `run_folder`'s plugins.txt lists are loaded: those already loaded (named with
// --plugin or LNT_PLUGINS) pass; the others are loaded only when trusted, else UntrustedPluginError.
void load_recorded_plugins(const std::filesystem::path& run_folder);

}  // namespace lnt
