// A sweep's plan: the experiment a SweepRequest names, its runs in order, the
// plan file OUT/sweep-plan.json that `--status`, `--collect`, `--archive` and
// a Slurm task read back to find the same runs, and the checks that keep one
// sweep per out folder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "lnt/sweep/experiment_plan.hpp"
#include "lnt/sweep/sweep.hpp"
#include "lnt/sweep/sweep_request.hpp"

namespace lnt {

// The experiment the request names, with its tier, seeds, grid and out folder; no runs yet.
Sweep describe_sweep(const SweepRequest& request);
// Expand it into its runs; `overrides` are every run's. With `check_configs`, every run's exact
// config is loaded, so that a bad key fails before any run starts.
void plan_sweep(Sweep& sweep, const std::vector<std::string>& overrides, bool check_configs = true);

// Two threads per run pay only while a core is free for each. Returns the overrides every run
// gets: the user's, and one thread per run when the cores per run are fewer than 2 (unless the
// user chose).
std::vector<std::string> thread_policy(const std::vector<std::string>& user_overrides, double cores_per_run);

// Refuses (UserError) an out folder that holds the plan of another sweep, one with a run this
// sweep does not plan, unless `overwrite`: the same sweep, or one with more seeds or cells, goes
// on in it.
void check_plan_folder(const Sweep& sweep, bool overwrite);

// Write OUT/sweep-plan.json (atomically): what `read_plan` needs to find the same runs.
// `backend` ("local", "slurm") is recorded for `--status`.
void write_plan(const Sweep& sweep, const SweepRequest& request, const std::string& backend);
// The sweep planned in `folder` by an earlier sweep; throws UserError when there is none, or
// when its files have changed since. `backend` and `plan`, if given, receive the recorded
// backend and the plan file as it is written.
Sweep read_plan(const std::filesystem::path& folder, std::string* backend = nullptr, nlohmann::json* plan = nullptr);

// The env steps of the last row of FOLDER/progress.csv; -1 without one.
int64_t steps_done(const std::filesystem::path& folder);
// The env steps a planned run is to make (its config's run.total_steps).
int64_t total_steps_of(const PlannedRun& run);

}  // namespace lnt
