// How a sweep makes one of its planned runs in this sitting, decided from what
// the run's folder holds: fresh, resumed from its checkpoint, started again,
// or finished before; and the attempts tried in turn while a resume is refused
// for a damaged checkpoint.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lnt/sweep/experiment_plan.hpp"

namespace lnt {

// One way of making a run: `lnt train CONFIG OVERRIDES`, or `lnt train --resume FOLDER`.
struct RunAttempt {
  std::string config;                  // Config file; empty with resume.
  std::vector<std::string> overrides;  // section.key=value.
  std::string resume;                  // Run folder to continue from its last checkpoint.
  bool resume_previous = false;        // From the checkpoint before the last (a damaged latest).
  bool overwrite = false;              // Reuse a run folder that already holds a run.
};

// A planned run and how it is made in this sitting.
struct RunJob {
  PlannedRun run;
  enum class Start { fresh, resume, restart, finished } start = Start::fresh;
  std::vector<RunAttempt> attempts;  // Tried in turn while resuming fails for a damaged checkpoint.
};

// From what the run's folder in `out` holds. A folder of another config is a UserError: a sweep
// must not mix runs. With `overwrite`, every run starts again.
RunJob plan_job(PlannedRun run, const std::filesystem::path& out, bool overwrite);
// Every planned run of the sweep in `out`, in order.
std::vector<RunJob> plan_jobs(const std::vector<PlannedRun>& runs, const std::filesystem::path& out, bool overwrite);

// The arguments of `lnt train` that make an attempt, after the binary's path.
std::vector<std::string> train_arguments(const RunAttempt& attempt);

}  // namespace lnt
