// A sweep's tables and figures made again from its folder.
#include "lnt/sweep/sweep_collect.hpp"

#include <fstream>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "lnt/core/error.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/sweep/run_state.hpp"
#include "lnt/sweep/sweep_plan.hpp"
#include "lnt/sweep/sweep_report.hpp"

namespace lnt {
namespace fs = std::filesystem;

namespace {

// Whether the sweep's folder holds a report (NAME.json) of every one of its runs.
bool holds_every_run(const Sweep& sweep) {
  std::ifstream in(SweepFolder(sweep.out).report_json(sweep.report_name()));
  if (!in) return false;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return report.is_object() && report.contains("runs") && report["runs"].size() == sweep.runs.size();
}

}  // namespace

CollectResult collect_sweep(const fs::path& folder, std::ostream& out, std::ostream& err) {
  const Sweep sweep = read_plan(folder);
  const FolderLock lock(sweep.out, "lnt sweep --collect");
  ReportOptions options;
  if (const double total = sittings_total(sweep.out); total > 0) options.wall_seconds = total;
  CollectResult result;
  // a table of every run is not replaced by one of some of them (one of some runs is, as they finish)
  if (holds_every_run(sweep))
    for (const PlannedRun& run : sweep.runs)
      if (const RunState state = run_state(folder / run.name, summary_in(folder / run.name));
          state != RunState::finished)
        result.not_finished.push_back(run.name + " (" + to_string(state) + ")");
  if (!result.complete()) {
    // the table of the runs that are finished goes beside the complete one, in partial/
    result.partial = sweep.out / "partial";
    std::error_code ec;
    fs::create_directories(result.partial, ec);
    if (ec) throw IoError("cannot create '" + result.partial.string() + "': " + ec.message());
    options.figures = false;
    options.into = result.partial;
    report_sweep(sweep, out, options);
    err << "error: " << result.not_finished.size() << " of " << sweep.runs.size() << " runs are not finished:";
    for (const auto& name : result.not_finished) err << " " << name;
    err << "\nthe table, headline, JSON, CSV and figures of every run in " << folder.string()
        << " are kept as they are; the table of the finished runs is in " << result.partial.string()
        << "; `lnt sweep --status " << folder.string() << "` shows each run's state\n";
    return result;
  }
  result.not_finished = report_sweep(sweep, out, options);
  if (result.complete()) {
    std::error_code ec;
    fs::remove_all(sweep.out / "partial", ec);  // a table of fewer runs, from an earlier --collect
    return result;
  }
  err << "error: " << result.not_finished.size() << " of " << sweep.runs.size() << " runs are not finished:";
  for (const auto& m : result.not_finished) err << " " << m;
  err << "\nthe table holds the others; `lnt sweep --status " << folder.string() << "` shows each run's state\n";
  return result;
}

}  // namespace lnt
