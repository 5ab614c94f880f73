// The Slurm backend of `lnt sweep`: the sweep's unfinished runs as one job
// array, submitted with sbatch; and what the queue says of them (squeue, and
// sacct where the cluster keeps accounting). OUT/slurm/ holds the batch
// script, for a user to read and submit again, and the ids of the jobs submitted.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"
#include "lnt/sweep/run_job.hpp"
#include "lnt/sweep/sweep.hpp"

namespace lnt::cli {

// The options of this sweep: the experiment file's [slurm], its tier's, then the flags.
SlurmOptions slurm_options_of(const Sweep& sweep, const SweepOptions& options);

// Everything checked before sbatch runs: sbatch on the PATH, an absolute
// out folder, the options. Throws UserError naming the problem.
void check_slurm_submission(const Sweep& sweep, const SlurmOptions& slurm);

// Write OUT/slurm/sweep.sbatch and submit the unfinished jobs as one array.
// The `replaced` run folders (--overwrite) are removed only once sbatch has
// taken the job, held until then. Returns the process exit code: 0
// submitted, 1 when sbatch failed (its stderr shown).
int submit_to_slurm(const Sweep& sweep, const SlurmOptions& slurm, const std::vector<RunJob>& jobs,
                    const std::vector<std::filesystem::path>& replaced);

// One array task as the queue knows it.
struct QueuedTask {
  std::string id;      // "1234_5".
  std::string state;   // PENDING, RUNNING, REQUEUED, COMPLETED, FAILED, ... (squeue, or sacct).
  std::string reason;  // squeue's reason for a pending task.
};

// The sweep's tasks by array index, from the jobs in OUT/slurm/jobs.csv: in
// the queue now (squeue) or, where sacct works, ended. Empty without Slurm.
std::map<int, QueuedTask> slurm_tasks(const std::filesystem::path& out);

// The sweep's jobs still in the queue (squeue), to refuse submitting them
// twice; throws UserError when squeue fails for another reason than jobs gone.
std::vector<std::string> slurm_jobs_in_queue(const std::filesystem::path& out);

}  // namespace lnt::cli
