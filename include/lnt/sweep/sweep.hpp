// A sweep: an experiment (an experiment file at a tier, or configs from the
// command line) with its out folder and its runs in order, as `lnt sweep`
// plans it and as its table, headline and figures are made from.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "lnt/sweep/experiment_plan.hpp"

namespace lnt {

// What the sweep runs: an experiment file at a tier, or configs from the command line.
struct Sweep {
  ExperimentSpec spec;
  std::optional<ExperimentTier> tier;  // With the command line's seeds, if given.
  bool from_file = false;
  std::filesystem::path out;
  std::vector<std::string> overrides;  // Every run's, on top of the plan's: --set and the thread policy.
  std::vector<PlannedRun> runs;        // By seed, then cell: the order they start in, and Slurm's array index.

  // The name of its report files: experiment.json or sweep.json, ...
  std::string report_name() const { return from_file ? "experiment" : "sweep"; }
};

}  // namespace lnt
