// `lnt export`: a run folder's trained policies and abort test as ONNX models,
// with a JSON file of the spaces, the abort rule and Q_min, and 200 check rows
// (observations, proposed actions, and lnt's own answers) that a runtime on
// the robot can be tested against.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace lnt {

struct ExportOptions {
  int64_t check_rows = 200;  // Rows of check.json.
  uint64_t seed = 0;         // Of the check rows' episodes and random proposals.
};

// Write the export of `run_folder` into `out` (created); returns the files written. The
// abort test is the reset critics' (a run's failure critic, if enabled, is not exported:
// export.json says so).
std::vector<std::filesystem::path> export_run(const std::filesystem::path& run_folder, const std::filesystem::path& out,
                                              const ExportOptions& options = {});

}  // namespace lnt
