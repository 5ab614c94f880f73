// Where a planned run of a sweep stands, read from its folder (summary,
// checkpoint, lock) and, when it was submitted, its Slurm state: what
// `--status` shows and what `--collect` requires of every run.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>

#include "lnt/run/run_summary.hpp"

namespace lnt {

// The states in the order `--status` counts them.
enum class RunState { finished, running, pending, interrupted, failed, not_started, damaged };
inline constexpr std::array<const char*, 7> kRunStateNames{"finished", "running",     "pending", "interrupted",
                                                           "failed",   "not started", "damaged"};
inline const char* to_string(RunState s) { return kRunStateNames[static_cast<size_t>(s)]; }

// The run's summary if its folder has a readable one.
std::optional<RunSummary> summary_in(const std::filesystem::path& folder);
// A run's state from its folder, its summary (summary_in) and its Slurm state ("" when never
// submitted, else squeue's or sacct's word for it).
RunState run_state(const std::filesystem::path& folder, const std::optional<RunSummary>& summary,
                   const std::string& slurm_state = "");

}  // namespace lnt
