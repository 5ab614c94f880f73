// A subcommand of the lnt binary as its own file defines it: it adds itself and
// its options (bound to its own settings) to the command line, runs once the
// line is parsed, and names the run folder whose recorded plugins it needs.
// cli_main.cpp lists the registration functions, one line each (LNT_SUBCOMMANDS);
// a static initialiser would not do: lnt::cli is a static library, and the
// linker drops an object file of it that nothing refers to.
#pragma once

#include <memory>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace lnt::cli {

class Subcommand {
 public:
  explicit Subcommand(CLI::App* command) : command_(command) {}
  virtual ~Subcommand() = default;
  // Whether this is the subcommand the line named.
  bool chosen() const;
  // Run it; the process exit code. Throws lnt::UserError for bad input (exit 2).
  virtual int run() = 0;
  // The folder whose recorded plugins it loads (a run it resumes, evaluates, exports or renders; a
  // sweep's Slurm task); "" when it runs no folder's code (reading tables and status never does).
  virtual std::string run_folder() const { return ""; }

 protected:
  CLI::App* command_;  // Its CLI11 subcommand.
};

// Each subcommand's registration, defined in the file of its code.
using AddSubcommand = std::unique_ptr<Subcommand> (*)(CLI::App& app);

}  // namespace lnt::cli

// Every subcommand, in the order `lnt --help` lists them: X(name of its add_<name> function).
#define LNT_SUBCOMMANDS(X) \
  X(train)                 \
  X(eval)                  \
  X(export)                \
  X(envs)                  \
  X(keys)                  \
  X(metrics)               \
  X(check_env)             \
  X(baseline)              \
  X(plot)                  \
  X(bench)                 \
  X(render)                \
  X(sweep)                 \
  X(compare)               \
  X(demo)

#define LNT_DECLARE_SUBCOMMAND(name) std::unique_ptr<Subcommand> add_##name(CLI::App& app);
namespace lnt::cli {
LNT_SUBCOMMANDS(LNT_DECLARE_SUBCOMMAND)
}  // namespace lnt::cli
