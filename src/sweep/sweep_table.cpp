// A sweep's finished runs by cell, with every figure the report shows, computed once.
#include "lnt/sweep/sweep_table.hpp"

#include <algorithm>
#include <stdexcept>

#include "lnt/core/error.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {
namespace fs = std::filesystem;

namespace {

std::vector<double> values_of(const std::vector<RunSummary>& summaries, const RunMetric& metric) {
  std::vector<double> out;
  for (const auto& s : summaries)
    if (const auto v = metric.value(s)) out.push_back(*v);
  return out;
}

double mean_of_metric(const std::vector<RunSummary>& runs, const char* metric) {
  const std::vector<double> v = values_of(runs, run_metric(metric));
  return v.empty() ? 0.0 : mean_of(v);
}

// The finished runs' summaries, by cell in the order planned.
void gather(const Sweep& sweep, const std::vector<int>* exit_codes, SweepTable& table) {
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& run = sweep.runs[i];
    const fs::path folder = sweep.out / run.name;
    std::optional<RunSummary> s;
    std::error_code ec;
    if ((!exit_codes || (*exit_codes)[i] == 0) && fs::exists(RunFolder(folder).summary(), ec)) {
      try {
        s = read_run_summary(folder);
      } catch (const UserError&) {  // unreadable: missing, as a run that did not finish
      }
    }
    if (!s || s->status == RunStatus::failed || s->status == RunStatus::interrupted) {
      table.missing.push_back(run.name + (s ? " (" + to_string(s->status) + ")" : ""));
      continue;
    }
    auto row =
        std::find_if(table.rows.begin(), table.rows.end(), [&](const SweepRow& r) { return r.cell() == run.cell; });
    if (row == table.rows.end()) {
      row = table.rows.insert(table.rows.end(), SweepRow{});
      row->planned = &run;
    }
    row->runs.push_back(*s);
    row->folders.push_back(run.name);
    table.summaries.push_back(*s);
    table.run_folders.push_back(folder.string());
  }
}

const SweepRow* status_quo_of(const SweepTable& table, const std::string& task) {
  for (const SweepRow& row : table.rows) {
    const RunSummary& first = row.runs.front();
    if (first.mode == Mode::status_quo && task_of(first) == task) return &row;
  }
  return nullptr;
}

HardResetChange hard_reset_change(const SweepRow& row) {
  HardResetChange h;
  if (!row.status_quo) return h;
  const auto change = [](double x, double reference) -> std::optional<double> {
    if (!(reference > 0)) return std::nullopt;
    return x / reference - 1.0;
  };
  const std::vector<RunSummary>& runs = row.runs;
  const std::vector<RunSummary>& sq = row.status_quo->runs;
  const double resets = mean_of_metric(runs, "hard_resets"), sq_resets = mean_of_metric(sq, "hard_resets");
  h.per_run = change(resets, sq_resets);
  h.per_episode =
      change(mean_of_metric(runs, "hard_resets_per_episode"), mean_of_metric(sq, "hard_resets_per_episode"));
  const double steps = mean_of_metric(runs, "forward_steps"), sq_steps = mean_of_metric(sq, "forward_steps");
  if (steps > 0 && sq_steps > 0) h.per_forward_step = change(resets / steps, sq_resets / sq_steps);
  h.never_aborted = runs.front().mode == Mode::lnt && mean_of_metric(runs, "early_aborts") == 0.0;
  return h;
}

// The metric over the row's seeds, and against its task's status quo (not against itself).
MetricCell metric_cell(const SweepRow& row, const RunMetric& m) {
  MetricCell out;
  out.metric = &m;
  out.values = values_of(row.runs, m);
  const std::string key = row.cell() + "|" + m.name;
  out.aggregate = aggregate_seeds(out.values, key);
  if (row.status_quo && row.status_quo != &row)
    out.vs_status_quo = improvement(out.values, values_of(row.status_quo->runs, m), m.better, key + "|vs status quo");
  return out;
}

}  // namespace

std::string task_of(const RunSummary& s) {
  std::string task = s.env + "|" + std::to_string(s.horizon) + "|" + std::to_string(s.total_steps);
  if (s.grid)
    for (const auto& row : s.grid->cells) task += "|" + row;
  return task;
}

const MetricCell& SweepRow::metric(const RunMetric& m) const {
  for (const MetricCell& c : metrics)
    if (c.metric == &m) return c;
  throw std::logic_error(std::string("sweep table: the row of ") + cell() + " has no metric " + m.name);
}

SweepTable make_sweep_table(const Sweep& sweep, const std::vector<int>* exit_codes) {
  SweepTable table;
  for (const auto& m : sweep.spec.metrics) table.columns.push_back(&run_metric(m));
  table.metrics = with_eval_trends(table.columns);
  table.reported_metrics = table.metrics.size();
  for (const std::string& name : sweep.spec.headline.empty() ? sweep.spec.trade_off : sweep.spec.headline)
    if (std::find(table.metrics.begin(), table.metrics.end(), &run_metric(name)) == table.metrics.end())
      table.metrics.push_back(&run_metric(name));
  gather(sweep, exit_codes, table);
  for (SweepRow& row : table.rows) row.status_quo = status_quo_of(table, task_of(row.runs.front()));
  for (SweepRow& row : table.rows) {
    row.vs_status_quo = hard_reset_change(row);
    row.idle = compare_with_idle(row.runs, row.cell() + "|eval_return_last_k");
    for (const RunMetric* m : table.metrics) row.metrics.push_back(metric_cell(row, *m));
  }
  return table;
}

}  // namespace lnt
