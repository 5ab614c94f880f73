// One training run from a config: builds the environment and agents, runs the
// trainer to its budget with deployed evaluations, and writes the run folder.
#pragma once

#include <exception>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "lnt/config/config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/run/callbacks.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/run_summary.hpp"

namespace lnt {

// How a run behaves around its config.
struct RunOptions {
  bool overwrite = false;          // Reuse a run folder that already holds a run.
  bool progress = true;            // Print a progress line every run.progress_every_seconds.
  bool plots = true;               // Write plots/ with the plot script at the end.
  bool plots_when_stopped = true;  // Also when a signal stopped the run (off under a time limit).
  std::ostream* log = nullptr;     // Progress and messages (default: std::cerr).
  // Asked after every episode: true stops the run as a stop signal does (checkpointed,
  // resumable). The Python module asks whether Ctrl-C was pressed.
  std::function<bool()> should_stop;
  // Called on every step, evaluation, episode and checkpoint (run/callbacks.hpp), in this order;
  // any may stop the run. A resume given the same callbacks gives them back their state.
  std::vector<std::shared_ptr<Callback>> callbacks;
  // The caller's forward learner in place of the one the config's [agent] builds, made for the run's
  // environment (the safety wrapper's stand-in for a learner outside lnt); empty: the config's.
  std::function<std::unique_ptr<Agent>(const Environment& env)> forward_agent;
  // Deployed evaluations of the forward agent (every run.eval_every_steps and the final one). Off, the
  // summary's final evaluation has 0 episodes; the idle policy is still evaluated.
  bool evaluate = true;
  // What continues the run, in its messages ("... then lnt train --resume FOLDER continues it").
  std::string resume_command = "lnt train --resume";
};

// The outcome of a run.
struct RunResult {
  std::filesystem::path folder;  // The run folder.
  RunSummary summary;            // What summary.json holds.
  bool ok = true;                // False when the run stopped on an error (summary says which).
  // When the environment failed (summary.status "failed"): the EnvironmentError, its own exception nested
  // in it, for a caller that raises it on (Python does) after the run folder is written.
  std::exception_ptr environment_failure;
  // When a callback threw (summary.status "failed"): its own exception, for a caller that raises it on.
  std::exception_ptr callback_failure;
};

// Train as the config says and write the run folder.
// Throws ConfigError/UserError for bad input found before training starts.
RunResult train_run(const ExperimentConfig& config, const RunOptions& options = {});

// Continue a run from its last checkpoint (config.toml and checkpoints/ in
// `folder`), e.g. with a larger run.total_steps; progress.csv is cut to the
// checkpoint's episodes and appended to. With one thread and a fixed seed the
// numbers equal those of a run never stopped. `from` previous: from the
// generation before the latest, which becomes the latest (the damaged one is
// kept as checkpoints.damaged/). Both take the run folder's lock (folder_lock.hpp).
RunResult resume_run(const std::filesystem::path& folder, const std::vector<std::string>& overrides,
                     const RunOptions& options = {}, CheckpointGeneration from = CheckpointGeneration::latest);

// The names train_run and resume_run had before (lnt/experiment/experiment.hpp); kept for a release.
[[deprecated("lnt::run_experiment is lnt::train_run now")]] inline RunResult run_experiment(
    const ExperimentConfig& config, const RunOptions& options = {}) {
  return train_run(config, options);
}
[[deprecated("lnt::resume_experiment is lnt::resume_run now")]] inline RunResult resume_experiment(
    const std::filesystem::path& folder, const std::vector<std::string>& overrides, const RunOptions& options = {},
    CheckpointGeneration from = CheckpointGeneration::latest) {
  return resume_run(folder, overrides, options, from);
}

// Run the plot script with the given arguments (run folders, --out ...); what it prints, its
// errors too, goes to `log`. Returns its exit code; -1 when python3 or the script cannot be found.
int run_plot_script(const std::vector<std::string>& arguments, std::ostream& log);

// Where the plot script is, the first that exists of: $LNT_PLOT_SCRIPT; the
// share/lnt folder beside the binary's bin/ (a build tree, an install tree
// wherever it was moved); the share folder of the lnt package the program was
// built against (set_package_share_dir); the install prefix lnt was configured with.
std::filesystem::path plot_script_path();

// The share/lnt folder of the installed lnt package a program was built
// against. lnt/lnt.hpp and lnt/cli.hpp register it by themselves in a program
// built with find_package(lnt), which knows where the package is now.
void set_package_share_dir(const std::filesystem::path& dir);

}  // namespace lnt
