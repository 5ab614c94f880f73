// What a sweep makes: the experiment (an experiment file at a tier, or configs
// from the command line), its runs in order, and how each run is made in this
// sitting from what its folder holds (fresh, resumed, started again, or
// finished before). The plan is also written to OUT/sweep-plan.json, so that
// `--status`, `--collect` and a Slurm task find the same runs from the folder.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "lnt/sweep/experiment_plan.hpp"
#include "lnt/sweep/sweep.hpp"

namespace lnt::cli {

using lnt::Sweep;  // lnt/sweep/sweep.hpp

// The experiment the options name, with its tier, seeds, grid and out folder; no runs yet.
Sweep describe_sweep(const SweepOptions& options);
// Expand it into its runs; `overrides` are every run's. Every run's exact
// config is loaded, so that a bad key fails before any run starts.
void plan_sweep(Sweep& sweep, const std::vector<std::string>& overrides, bool check_configs = true);

// Two threads per run pay only while a core is free for each. Returns the
// overrides every run gets: the user's, and one thread per run when `cores`
// per run are fewer than 2 (unless the user chose).
std::vector<std::string> thread_policy(const std::vector<std::string>& user_overrides, double cores_per_run);

// Write OUT/sweep-plan.json: what `read_plan` needs to find the same runs.
// The env steps of the last row of FOLDER/progress.csv; -1 without one.
int64_t steps_done(const std::filesystem::path& folder);

// Refuses (UserError) an out folder that holds the plan of another sweep, one
// with a run this sweep does not plan, unless `overwrite`: the same sweep, or
// one with more seeds or cells, goes on in it.
void check_plan_folder(const Sweep& sweep, bool overwrite);

void write_plan(const Sweep& sweep, const SweepOptions& options, const std::string& backend);
// The sweep planned in `folder` by an earlier `lnt sweep`; throws UserError
// when there is none, or when its files have changed since. `plan`, if given,
// receives the plan file as it is written.
Sweep read_plan(const std::filesystem::path& folder, std::string* backend = nullptr, nlohmann::json* plan = nullptr);

// Copy the compact outputs of the sweep in `folder` into `dest` (a results/ folder kept in a
// repository): each run's summary.json, config.toml and progress.csv, the tables, figures and
// sittings, and the experiment file and configs it was planned from, under dest/inputs/, with
// a plan that names them relative to `dest`. No checkpoint, no replay buffer. `lnt sweep
// --collect dest` then rebuilds the tables anywhere. Returns the number of runs copied.
int archive_sweep(const std::filesystem::path& folder, const std::filesystem::path& dest);

// How a planned run is made in this sitting.
struct Job {
  PlannedRun run;
  enum class Start { fresh, resume, restart, finished } start = Start::fresh;
  std::vector<TrainOptions> attempts;  // Tried in turn while resuming fails for a damaged checkpoint.
};

// From what the run's folder holds. A folder of another config is a UserError:
// a sweep must not mix runs. With `overwrite`, every run starts again.
Job plan_job(PlannedRun run, const std::filesystem::path& out, bool overwrite);

// `lnt train ...` of an attempt, for a child process.
std::vector<std::string> train_argv(const std::filesystem::path& self, const TrainOptions& attempt);

}  // namespace lnt::cli
