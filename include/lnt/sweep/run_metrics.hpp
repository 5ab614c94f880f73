// The figures a run's summary.json gives a comparison: hard resets, falls,
// aborts, deployed and lifetime reward. `lnt sweep` tables them (mean and sd
// over seeds, and intervals: seed_aggregate.hpp); an experiment file names
// the ones it plots.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lnt/run/run_summary.hpp"

namespace lnt {

// Which way a metric improves: P(improvement) reads it so (hard resets and
// falls: lower); `neither` for counts that are neither good nor bad.
enum class Better { higher, lower, neither };

const char* to_string(Better better);

struct RunMetric {
  const char* name;                                           // Key in experiment.json, sweep.json and the CSV files.
  const char* header;                                         // Column title of the printed table.
  const char* doc;                                            // One line: what it counts (axis labels of the figures).
  int precision;                                              // Decimals in the table.
  int width;                                                  // Column width of the table.
  Better better;                                              // Which way it improves.
  std::optional<double> (*value)(const RunSummary& summary);  // nullopt where it does not apply.
};

// Every metric, in table order.
const std::vector<RunMetric>& run_metrics();

// The metric called `name`, or nullptr.
const RunMetric* find_run_metric(const std::string& name);
// The metric called `name`, which must exist (an experiment file's metrics are checked when it is read).
const RunMetric& run_metric(const std::string& name);

// The columns of a plain `lnt sweep` (and `lnt demo`) table.
const std::vector<std::string>& default_table_metrics();

}  // namespace lnt
