// A sweep's finished runs as a typed table, computed once: one row per cell
// with its runs, each metric's aggregate over seeds and P(improvement) on the
// status quo of its task, its hard resets against that status quo, and doing
// nothing beside it. table.txt, the CSV, the JSON and headline.md are views of
// it (sweep_report.hpp); a program of its own reads the numbers directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lnt/core/statistics.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/sweep/run_metrics.hpp"
#include "lnt/sweep/seed_aggregate.hpp"
#include "lnt/sweep/sweep.hpp"

namespace lnt {

// Below this many seeds an interval is marked: it says little.
inline constexpr size_t kFewSeeds = 3;

// One metric of one cell.
struct MetricCell {
  const RunMetric* metric = nullptr;
  std::vector<double> values;              // One per run that has it.
  std::optional<SeedAggregate> aggregate;  // None without values.
  std::optional<Estimate> vs_status_quo;   // P(this cell does better), against its task's status quo.

  bool few_seeds() const { return values.size() < kFewSeeds; }
};

// A cell's hard resets against the status quo of its task, as relative
// changes (x / status quo - 1) per run (the same env steps), per forward
// episode and per forward step, and whether an LNT cell never aborted (then
// its fewer resets per run are only fewer episodes: its reset phases took
// steps the forward agent would otherwise have had).
struct HardResetChange {
  std::optional<double> per_run, per_episode, per_forward_step;
  bool never_aborted = false;
};

struct SweepRow {
  const PlannedRun* planned = nullptr;   // The cell's first planned run: its name, config and grid values.
  std::vector<RunSummary> runs;          // The finished ones, in the order planned.
  std::vector<std::string> folders;      // Their run folders' names.
  const SweepRow* status_quo = nullptr;  // The status-quo row of the same task and budget, if any (maybe this one).
  HardResetChange vs_status_quo;
  IdleComparison idle;              // The idle return of the runs and whether they beat it.
  std::vector<MetricCell> metrics;  // Those of SweepTable::metrics, in its order.

  const std::string& cell() const { return planned->cell; }
  // The metric `m` of the row (one of the table's).
  const MetricCell& metric(const RunMetric& m) const;
};

struct SweepTable {
  std::vector<const RunMetric*> columns;  // The table's mean +- sd columns: the experiment's metrics.
  // Every metric a row holds: the columns with their evaluation trends (the intervals, CSV and
  // JSON), then the headline's that are not among them.
  std::vector<const RunMetric*> metrics;
  size_t reported_metrics = 0;           // The first this many of `metrics` are the intervals', CSV's, JSON's.
  std::vector<SweepRow> rows;            // Cells with a finished run, in the order planned.
  std::vector<std::string> run_folders;  // Every finished run's folder.
  std::vector<std::string> missing;      // Runs that did not finish: stopped, failed, unreadable.
  std::vector<RunSummary> summaries;     // Every finished run's summary, in the order planned.
};

// The table of the sweep's finished runs, read from their folders. `exit_codes`, when given,
// are this sitting's: a run that did not exit 0 is missing.
SweepTable make_sweep_table(const Sweep& sweep, const std::vector<int>* exit_codes = nullptr);

// The task a run solved: runs compare with the status quo of the same task and budget.
std::string task_of(const RunSummary& summary);

}  // namespace lnt
