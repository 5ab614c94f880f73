// `lnt export`: a run folder's trained policies and abort test as ONNX models,
// with a JSON file of the spaces, the abort rule and Q_min, and 200 check rows
// (observations, proposed actions, and lnt's own answers) that a runtime on
// the robot can be tested against.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/config/config.hpp"

namespace lnt {

// A run folder's config, environment and agents, with only the networks of
// its latest checkpoint loaded (no optimiser, no replay buffer).
struct TrainedRun {
  ExperimentConfig config;
  std::unique_ptr<Environment> env;
  std::unique_ptr<Agent> forward, reset;  // reset: Leave No Trace runs only
};
// Throws UserError naming the folder or file that is missing, damaged, or of
// an algorithm that cannot give its networks.
TrainedRun load_trained_run(const std::filesystem::path& run_folder);

// True when `path` is a folder `lnt export` wrote (it holds export.json).
bool is_export_folder(const std::filesystem::path& path);

struct ExportOptions {
  int64_t check_rows = 200;  // Rows of check.json.
  uint64_t seed = 0;         // Of the check rows' episodes and random proposals.
};

// Write the export of `run_folder` into `out` (created); returns the files written.
std::vector<std::filesystem::path> export_run(const std::filesystem::path& run_folder,
                                              const std::filesystem::path& out, const ExportOptions& options = {});

}  // namespace lnt
