// A sweep as one Slurm job array: the submission options (from an experiment
// file's [slurm] tables or `lnt sweep --slurm-*` flags), checked before
// anything is submitted, and the batch script each array task runs. One task
// is one run; it is requeueable, and asks for USR1 two minutes before its time
// limit so that the run stops with a checkpoint and goes back in the queue.
// docs/cluster.md has the walk-through.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lnt/core/fields.hpp"

namespace lnt {

// What `sbatch` is asked for; an empty or 0 field is left to the cluster's
// defaults. The one list of its keys: a [slurm] table of an experiment file
// is read with it, the `--slurm-*` flags are made from it, `lnt keys
// --experiment` documents it.
struct SlurmOptions {
  std::string partition;
  std::string time;
  int64_t cpus_per_task = 0;
  std::string mem;
  std::string account;
  int64_t max_running = 0;
  std::vector<std::string> extra;

  void fields(FieldVisitor& f);
  int cpus() const { return cpus_per_task > 0 ? static_cast<int>(cpus_per_task) : 2; }
  // `over`'s set fields replace these; its extra lines come after these.
  void merge(const SlurmOptions& over);
};

// Throws ConfigError naming `where` (a file's key prefix or "--slurm-") and
// the key when a value is malformed, so that nothing is submitted with it.
void check_slurm_options(SlurmOptions options, const std::string& where);

// What the batch script needs beyond the options.
struct SlurmJob {
  std::string name;                  // --job-name: "lnt-" + the sweep's name.
  int tasks = 0;                     // Array indices 0 .. tasks-1.
  std::filesystem::path lnt_binary;  // Absolute: the path every node runs.
  std::filesystem::path out;         // Absolute: the sweep folder on the shared filesystem.
};

// Seconds before the time limit at which the batch shell gets USR1.
constexpr int kSlurmWarningSeconds = 120;

// The batch script: `lnt sweep --task $SLURM_ARRAY_TASK_ID --out OUT`,
// which makes, resumes or skips the task's run. Slurm's own stop signal
// (scancel, requeue, preemption) reaches every process of the task, so the
// script relays only the USR1 of the time limit; a run it stopped that way
// is put back in the queue.
std::string slurm_job_script(const SlurmOptions& options, const SlurmJob& job);

}  // namespace lnt
