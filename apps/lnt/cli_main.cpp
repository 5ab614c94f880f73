// The lnt command line, lnt::cli_main: a subcommand each for training, reading
// and comparing runs, listing what is registered, benchmarks and rendering,
// each defined in the file of its code (subcommand.hpp). This file only adds
// them, parses the command line, loads plugins and maps errors to exit codes.
// The lnt binary is cli_main alone; a user's program that registers its own
// environments or algorithms first and then calls it is a complete lnt too.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <c10/util/Exception.h>

#include "lnt/cli.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/run/folders.hpp"
#include "subcommand.hpp"

namespace {

constexpr int kUserErrorExit = 2;

// Edits (insertions, deletions, substitutions) from a to b.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// "unknown command 'trian'; did you mean 'train'?" when the first word names no command.
std::optional<std::string> unknown_command(const CLI::App& app, const std::string& word) {
  std::string nearest;
  size_t best = 3;  // more edits than this is no suggestion
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (command->get_name() == word) return std::nullopt;
    names.push_back(command->get_name());
    if (const size_t d = edit_distance(word, command->get_name()); d < best) {
      best = d;
      nearest = command->get_name();
    }
  }
  std::string message = "unknown command '" + word + "'";
  if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return message + "\ncommands: " + list + " (lnt --help says what each does)";
}

// LNT_PLUGINS, then --plugin, then those a run folder recorded; LNT_PLUGINS is then set to
// them all, so that the processes this one starts (sweep runs, Slurm tasks) load them too.
void load_plugins(const std::vector<std::string>& given, const std::string& run_folder, bool trust) {
  lnt::load_plugins_from_environment();
  for (const std::string& path : given) lnt::load_plugin(path);
  if (trust) lnt::trust_recorded_plugins(true);
  // only a folder that holds a run (or a sweep) says which code it needs; the command names any other
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!run_folder.empty() &&
      (fs::exists(lnt::RunFolder(run_folder).config(), ec) || lnt::SweepFolder(run_folder).holds_sweep()))
    lnt::load_recorded_plugins(run_folder);
  std::string list;
  for (const std::string& path : lnt::loaded_plugins()) list += (list.empty() ? "" : ":") + path;
  if (!list.empty()) setenv("LNT_PLUGINS", list.c_str(), 1);
}

}  // namespace

bool lnt::cli::Subcommand::chosen() const { return static_cast<bool>(*command_); }

int lnt::cli_main(int argc, char** argv) {
  CLI::App app{"lnt: Leave No Trace, safe and reset-free reinforcement learning"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("lnt ") + LNT_VERSION);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "load this plugin first, a shared library defining LNT_PLUGIN (repeat; also LNT_PLUGINS=A.so:B.so)")
      ->allow_extra_args(false);
  bool trust_plugins = false;
  app.add_flag("--trust-plugins", trust_plugins,
               "load the plugins the run folder records (plugins.txt) without naming them: its code runs");
  std::vector<std::unique_ptr<lnt::cli::Subcommand>> subcommands;
#define LNT_ADD_SUBCOMMAND(name) subcommands.push_back(lnt::cli::add_##name(app));
  LNT_SUBCOMMANDS(LNT_ADD_SUBCOMMAND)
#undef LNT_ADD_SUBCOMMAND
  if (argc > 1 && argv[1][0] != '-')
    if (const std::optional<std::string> message = unknown_command(app, argv[1])) {
      std::cerr << "error: " << *message << "\n";
      return kUserErrorExit;
    }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUserErrorExit;
  }

  try {
    for (const auto& command : subcommands)
      if (command->chosen()) {
        load_plugins(plugins, command->run_folder(), trust_plugins);
        return command->run();
      }
    return 0;
  } catch (const lnt::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kUserErrorExit;
  } catch (const c10::Error& e) {
    // libtorch's own message, without its backtrace
    const std::string what = e.what_without_backtrace();
    std::cerr << "error: " << what.substr(0, what.find('\n')) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; are buffer_size, hidden or ensemble_size too large for this machine?\n";
    return kUserErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
