// A sweep as one Slurm job array: the submission options (from an experiment
// file's [slurm] tables or `lnt sweep --slurm-*` flags), checked before
// anything is submitted, and the batch script each array task runs. One task
// is one run; it is requeueable, and asks for USR1 two minutes before its time
// limit so that the run stops with a checkpoint and goes back in the queue.
// docs/cluster.md has the walk-through.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lnt {

// What `sbatch` is asked for; unset fields are left to the cluster's defaults.
struct SlurmOptions {
  std::optional<std::string> partition;  // --partition.
  std::optional<std::string> time;       // --time: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
  std::optional<int> cpus_per_task;      // --cpus-per-task; 2 if unset: one thread per agent.
  std::optional<std::string> mem;        // --mem: a number with an optional K, M, G or T.
  std::optional<std::string> account;    // --account.
  std::optional<int> max_running;        // Array tasks at once (--array=...%N); unset: no limit.
  std::vector<std::string> extra;        // More #SBATCH lines, each "--option" or "--option=value".

  int cpus() const { return cpus_per_task.value_or(2); }
  // `over`'s set fields replace these; its extra lines come after these.
  void merge(const SlurmOptions& over);
};

// The keys of a [slurm] table, in the order docs/cluster.md lists them.
const std::vector<std::string>& slurm_option_keys();

// Throws ConfigError naming `where` (a file's key prefix or "--slurm-") and
// the key when a value is malformed, so that nothing is submitted with it.
void check_slurm_options(const SlurmOptions& options, const std::string& where);

// What the batch script needs beyond the options.
struct SlurmJob {
  std::string name;                   // --job-name: "lnt-" + the sweep's name.
  int tasks = 0;                      // Array indices 0 .. tasks-1.
  std::filesystem::path lnt_binary;   // Absolute: the path every node runs.
  std::filesystem::path out;          // Absolute: the sweep folder on the shared filesystem.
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
