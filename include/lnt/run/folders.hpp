// The files of a run folder and of a sweep folder, each named once: every
// reader and writer in lnt (and a user's script, through these names) asks
// these types for a path instead of spelling a file name.
#pragma once

#include <filesystem>
#include <string>

#include "lnt/core/plugins.hpp"
#include "lnt/run/folder_lock.hpp"

namespace lnt {

namespace folder_detail {
// Whether `path` exists; an error (a folder that cannot be read) counts as no.
inline bool exists(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}
}  // namespace folder_detail

// A run folder: what `lnt train` writes and `--resume`, `eval`, `export`,
// `render` and `plot` read.
class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path config() const { return root_ / "config.toml"; }       // The resolved config.
  std::filesystem::path summary() const { return root_ / "summary.json"; }     // Status, counters, evaluations.
  std::filesystem::path progress() const { return root_ / "progress.csv"; }    // A row per forward episode.
  std::filesystem::path phases() const { return root_ / "phases.csv"; }        // A row per phase.
  std::filesystem::path control() const { return root_ / "control.csv"; }      // The real-time loop's latencies.
  std::filesystem::path checkpoints() const { return root_ / "checkpoints"; }  // The latest checkpoint.
  std::filesystem::path previous_checkpoints() const { return root_ / "checkpoints.previous"; }  // The one before.
  std::filesystem::path damaged_checkpoints() const { return root_ / "checkpoints.damaged"; }    // Kept, not read.
  std::filesystem::path staging_checkpoints() const { return root_ / "checkpoints.tmp"; }        // Being written.
  // A checkpoint folder's trainer state (beside the agents' files): its presence makes a checkpoint.
  static std::filesystem::path trainer_state(const std::filesystem::path& checkpoint) {
    return checkpoint / "trainer.json";
  }
  bool has_checkpoint() const { return folder_detail::exists(trainer_state(checkpoints())); }
  std::filesystem::path plugins() const { return root_ / kPluginsFile; }        // The run's plugins, a path a line.
  std::filesystem::path plots() const { return root_ / "plots"; }               // PNG figures.
  std::filesystem::path exported() const { return root_ / "export"; }           // `lnt export`'s default folder.
  std::filesystem::path lock() const { return root_ / FolderLock::kFileName; }  // Held while a process writes.

  // Whether the folder holds a run (its config.toml).
  bool holds_run() const { return folder_detail::exists(config()); }

 private:
  std::filesystem::path root_;
};

// A sweep folder: what `lnt sweep` writes, a run folder per planned run
// beside the plan, the logs and the report.
class SweepFolder {
 public:
  explicit SweepFolder(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path plan() const { return root_ / "sweep-plan.json"; }  // What --status/--collect re-plan from.
  std::filesystem::path table() const { return root_ / "table.txt"; }       // The report's table.
  std::filesystem::path headline() const { return root_ / "headline.md"; }  // Against the status quo.
  // The report as data, and as a row per cell and metric: REPORT.json and REPORT.csv.
  std::filesystem::path report_json(const std::string& report) const { return root_ / (report + ".json"); }
  std::filesystem::path report_csv(const std::string& report) const { return root_ / (report + ".csv"); }
  std::filesystem::path sittings() const { return root_ / "sittings.csv"; }  // Wall time of each sitting.
  std::filesystem::path logs() const { return root_ / "logs"; }              // A log per run.
  std::filesystem::path plots() const { return root_ / "plots"; }
  std::filesystem::path lock() const { return root_ / FolderLock::kFileName; }
  RunFolder run(const std::string& name) const { return RunFolder(root_ / name); }
  std::filesystem::path log_of(const std::string& run_name) const { return log_in(logs(), run_name); }
  static std::filesystem::path log_in(const std::filesystem::path& logs, const std::string& run_name) {
    return logs / (run_name + ".log");
  }

  // Whether the folder holds a sweep (its plan).
  bool holds_sweep() const { return folder_detail::exists(plan()); }

 private:
  std::filesystem::path root_;
};

// An export folder: what `lnt export` writes and `lnt::Policy`, `AbortMonitor`
// and Python's `lnt.Policy` load.
class ExportFolder {
 public:
  explicit ExportFolder(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path manifest() const { return root_ / "export.json"; }  // What the models are and do.
  std::filesystem::path check() const { return root_ / "check.json"; }      // Inputs and lnt's answers.
  std::filesystem::path forward_policy() const { return root_ / "forward_policy.onnx"; }
  std::filesystem::path reset_policy() const { return root_ / "reset_policy.onnx"; }
  std::filesystem::path abort_test() const { return root_ / "abort_test.onnx"; }  // The reset critics' veto.

  // Whether the folder holds an export (its manifest).
  bool holds_export() const { return folder_detail::exists(manifest()); }

 private:
  std::filesystem::path root_;
};

}  // namespace lnt
