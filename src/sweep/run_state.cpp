// Where a planned run of a sweep stands, from its folder and its Slurm state.
#include "lnt/sweep/run_state.hpp"

#include "lnt/core/error.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {
namespace fs = std::filesystem;

std::optional<RunSummary> summary_in(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(RunFolder(folder).summary(), ec)) return std::nullopt;
  try {
    return read_run_summary(folder);
  } catch (const UserError&) {
    return std::nullopt;  // unreadable: told as a run that did not finish
  }
}

RunState run_state(const fs::path& folder, const std::optional<RunSummary>& summary, const std::string& slurm_state) {
  std::error_code ec;
  // a summary that cannot be read (cut short, edited) is told as such, not as a run to resume
  if (!summary && fs::exists(RunFolder(folder).summary(), ec) && !FolderLock::is_held(folder) && slurm_state.empty())
    return RunState::damaged;
  if (summary && summary->status == RunStatus::failed) return RunState::failed;
  if (summary && summary->status != RunStatus::interrupted) return RunState::finished;
  if (slurm_state == "RUNNING" || slurm_state == "COMPLETING" || FolderLock::is_held(folder)) return RunState::running;
  if (slurm_state == "PENDING" || slurm_state == "REQUEUED" || slurm_state == "CONFIGURING" ||
      slurm_state == "REQUEUE_HOLD" || slurm_state == "SUSPENDED")
    return RunState::pending;
  if (summary || RunFolder(folder).has_checkpoint()) return RunState::interrupted;
  if (!slurm_state.empty() && slurm_state != "COMPLETED")
    return RunState::failed;  // ended (sacct) without a checkpoint
  return fs::exists(folder, ec) ? RunState::interrupted : RunState::not_started;
}

}  // namespace lnt
