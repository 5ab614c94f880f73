// A sweep kept in a repository: its compact outputs copied into a results/
// folder, where `lnt sweep --collect` (sweep_collect.hpp) rebuilds its tables
// on any machine.
#pragma once

#include <filesystem>

namespace lnt {

// Copy the compact outputs of the sweep in `folder` into `dest`: each finished run's
// summary.json, config.toml, progress.csv and phases.csv, the tables, figures and sittings,
// and the experiment file and configs it was planned from, under dest/inputs/, with a plan
// that names them relative to `dest`. No checkpoint, no replay buffer. Returns the number of
// runs copied.
int archive_sweep(const std::filesystem::path& folder, const std::filesystem::path& dest);

}  // namespace lnt
