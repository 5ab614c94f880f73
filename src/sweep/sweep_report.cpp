// The sweep's table, JSON, CSV and figures from its runs' folders.
#include "lnt/sweep/sweep_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/sweep/run_metrics.hpp"
#include "lnt/sweep/seed_aggregate.hpp"
#include "lnt/sweep/sweep_plan.hpp"
#include "lnt/sweep/sweep_table.hpp"

namespace lnt {
namespace fs = std::filesystem;

namespace {

std::string percent_text(const std::optional<double>& v) {
  if (!v) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(0) << 100.0 * *v << "%";
  return o.str();
}

// A metric's column: its width, and a space at least after its title.
int column_width(const RunMetric& m) { return std::max(m.width, static_cast<int>(std::strlen(m.header)) + 1); }

nlohmann::json or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::string mean_sd_text(const SeedAggregate& a, int precision) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << a.mean << " +- " << a.sd;
  return o.str();
}

// NaN (no value) is an empty field; an infinity stays one ("inf", "-inf": what CSV readers parse).
std::string csv_number(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return std::to_string(v);
}
std::string csv_number(const std::optional<double>& v) { return v ? csv_number(*v) : ""; }

// A metric's columns in the CSV: mean, sd, the mean's interval, the IQM with its interval, and
// P(improvement) on the status quo with its interval; their values, in the same order.
constexpr std::array<const char*, 10> kMetricCsvColumns{"_mean",  "_sd",      "_mean_low", "_mean_high",
                                                        "_iqm",   "_iqm_low", "_iqm_high", "_p_vs_status_quo",
                                                        "_p_low", "_p_high"};
std::array<double, kMetricCsvColumns.size()> metric_csv_values(const SeedAggregate& a, const Estimate& p) {
  return {a.mean, a.sd, a.mean_ci.low, a.mean_ci.high, a.iqm.value, a.iqm.low, a.iqm.high, p.value, p.low, p.high};
}

// One line per cell: mean +- sd over seeds of each metric; "vs s.quo"
// against the status-quo cell of the same task and budget, if there is one.
// Then one line per cell and metric: the mean and the interquartile mean
// with their 95% bootstrap intervals, and P(improvement) on the status quo.
// Printed, and written to table.txt, NAME.csv and NAME.json.
class TableWriter {
 public:
  TableWriter(const Sweep& sweep, const SweepTable& t, nlohmann::json& report, const fs::path& into)
      : sweep_(sweep),
        t_(t),
        report_(report),
        into_(into),
        metrics_(t.columns),
        all_metrics_(t.metrics.begin(), t.metrics.begin() + t.reported_metrics) {
    for (const SweepRow& row : t.rows) width_ = std::max(width_, static_cast<int>(row.cell().size()) + 2);
    for (const RunMetric* m : all_metrics_)
      metric_width_ = std::max(metric_width_, static_cast<int>(std::strlen(m->name)) + 2);
    // the idle return beside "learned", unless one of the metrics' columns already shows it
    const auto& names = sweep.spec.metrics;
    idle_column_ = std::find(names.begin(), names.end(), "idle_return") == names.end();
  }

  std::string write() {
    write_headers();
    report_["cells"] = nlohmann::json::array();
    for (const SweepRow& row : t_.rows) write_cell(row);
    if (any_headline_)
      table_ << "vs s.quo: hard resets against the status quo of the same task over the same env steps; per ep.: per "
                "forward episode; per fwd: per forward step\n";
    if (any_never_aborted_)
      table_ << "* never aborted: its fewer hard resets are fewer forward episodes (its reset phases took the steps), "
                "not early aborts\n";
    table_ << intervals_.str();
    if (any_few_seeds_) table_ << "! fewer than " << kFewSeeds << " seeds: the interval says little\n";
    write_file_atomically(SweepFolder(into_).report_csv(sweep_.report_name()), csv_.str());
    write_file_atomically(SweepFolder(into_).report_json(sweep_.report_name()), report_.dump(2) + "\n");
    write_file_atomically(SweepFolder(into_).table(), table_.str());
    return table_.str();
  }

 private:
  static constexpr int kEstimateWidth = 30;

  void write_headers() {
    table_ << std::left << std::setw(width_) << "config" << std::setw(6) << "runs" << std::setw(10) << "vs s.quo"
           << std::setw(9) << "per ep." << std::setw(9) << "per fwd";
    for (const RunMetric* m : metrics_) table_ << std::setw(column_width(*m)) << m->header;
    if (idle_column_) table_ << std::setw(14) << "idle return";
    table_ << "learned\n";
    csv_ << "config,runs";
    for (const GridAxis& axis : sweep_.spec.grid) csv_ << ',' << axis.key;
    csv_ << ",hard_resets_vs_status_quo,hard_resets_per_episode_vs_status_quo,"
            "hard_resets_per_forward_step_vs_status_quo,never_aborted";
    for (const RunMetric* m : all_metrics_)
      for (const char* column : kMetricCsvColumns) csv_ << ',' << m->name << column;
    csv_ << ",idle_return,beats_idle\n";
    intervals_ << "\n95% bootstrap intervals over seeds (" << BootstrapOptions{}.resamples
               << " resamples); P(> s.quo): chance that a run of the config does better than one of the status quo\n"
               << std::left << std::setw(width_) << "config" << std::setw(metric_width_) << "metric"
               << std::setw(kEstimateWidth) << "mean [95% CI]" << std::setw(kEstimateWidth) << "IQM [95% CI]"
               << "P(> s.quo) [95% CI]\n";
  }

  // The cell's line in the table, its row in the CSV, its entries in the JSON, its interval lines.
  void write_cell(const SweepRow& row) {
    const PlannedRun& planned = *row.planned;
    const std::string& c = planned.cell;
    const HardResetChange& vs = row.vs_status_quo;
    any_headline_ = any_headline_ || vs.per_run.has_value();
    any_never_aborted_ = any_never_aborted_ || vs.never_aborted;
    table_ << std::setw(width_) << c << std::setw(6) << row.runs.size() << std::setw(10)
           << percent_text(vs.per_run) + (vs.never_aborted ? "*" : "") << std::setw(9) << percent_text(vs.per_episode)
           << std::setw(9) << percent_text(vs.per_forward_step);
    csv_ << c << ',' << row.runs.size();
    nlohmann::json grid = nlohmann::json::object();
    for (const GridAxis& axis : sweep_.spec.grid) {
      std::string label;
      for (const auto& [key, value] : planned.grid)
        if (key == axis.key) label = value;
      csv_ << ',' << label;
      if (!label.empty()) grid[axis.key] = label;
    }
    csv_ << ',' << csv_number(vs.per_run) << ',' << csv_number(vs.per_episode) << ',' << csv_number(vs.per_forward_step)
         << ',' << (vs.never_aborted ? "true" : "false");
    const nlohmann::json headline{{"hard_resets_vs_status_quo", or_null(vs.per_run)},
                                  {"hard_resets_per_episode_vs_status_quo", or_null(vs.per_episode)},
                                  {"hard_resets_per_forward_step_vs_status_quo", or_null(vs.per_forward_step)},
                                  {"never_aborted", vs.never_aborted}};
    nlohmann::json group{{"runs", row.runs.size()}};
    group.update(headline);
    nlohmann::json entry{{"cell", c},
                         {"config", planned.config_name},
                         {"baseline", planned.baseline},
                         {"env", row.runs.front().env},
                         {"mode", to_string(row.runs.front().mode)},
                         {"grid", grid},
                         {"runs", row.folders},
                         {"metrics", nlohmann::json::object()}};
    entry.update(headline);
    write_metric_columns(row);
    write_idle(row.idle, entry);
    for (const RunMetric* m : all_metrics_) write_metric(c, row.metric(*m), group, entry);
    csv_ << idle_csv_;
    table_ << '\n';
    report_["groups"][c] = group;
    report_["cells"].push_back(entry);
  }

  // The table's mean +- sd columns of the cell.
  void write_metric_columns(const SweepRow& row) {
    for (const RunMetric* m : metrics_) {
      const std::optional<SeedAggregate>& a = row.metric(*m).aggregate;
      const std::string text = a ? mean_sd_text(*a, m->precision) : "-";
      // a value wider than its column still ends with a space before the next one
      table_ << std::setw(column_width(*m))
             << (text.size() < static_cast<size_t>(column_width(*m)) ? text : text + ' ');
    }
  }

  // The idle return and whether the cell beats it: the table's last columns, the JSON's entries.
  void write_idle(const IdleComparison& idle, nlohmann::json& entry) {
    if (idle_column_) {
      std::ostringstream idle_text;
      if (idle.idle_return) idle_text << std::fixed << std::setprecision(1) << *idle.idle_return;
      table_ << std::setw(14) << (idle.idle_return ? idle_text.str() : "-");
    }
    table_ << (idle.beats_idle ? (*idle.beats_idle ? "yes" : "not learned") : "-");
    entry["idle_return"] = or_null(idle.idle_return);
    entry["beats_idle"] = idle.beats_idle ? nlohmann::json(*idle.beats_idle) : nlohmann::json();
    // appended, not "," + ...: GCC 12 warns (wrongly) of an overflow in that operator+
    idle_csv_.assign(1, ',');
    idle_csv_ += csv_number(idle.idle_return);
    idle_csv_ += ',';
    idle_csv_ += idle.beats_idle ? (*idle.beats_idle ? "true" : "false") : "";
    idle_csv_ += '\n';
  }

  // One metric of the cell: its CSV columns, JSON entries and interval line.
  void write_metric(const std::string& c, const MetricCell& cm, nlohmann::json& group, nlohmann::json& entry) {
    const RunMetric& m = *cm.metric;
    const std::string key = m.name;
    if (!cm.aggregate) {
      csv_ << std::string(kMetricCsvColumns.size(), ',');
      group[key + "_mean"] = group[key + "_sd"] = nullptr;
      entry["metrics"][key] = nullptr;
    } else {
      const SeedAggregate& a = *cm.aggregate;
      const Estimate p = cm.vs_status_quo.value_or(Estimate{NAN, NAN, NAN});
      for (const double v : metric_csv_values(a, p)) csv_ << ',' << csv_number(v);
      group[key + "_mean"] = a.mean;
      group[key + "_sd"] = a.sd;
      group[key + "_iqm"] = a.iqm.value;
      nlohmann::json& e = entry["metrics"][key] = aggregate_json(a);
      e["values"] = cm.values;
      e["better"] = to_string(m.better);
      e["p_vs_status_quo"] = cm.vs_status_quo ? estimate_json(*cm.vs_status_quo) : nlohmann::json();
      // an interval over fewer than 3 seeds is marked: it says little
      const bool few_seeds = cm.few_seeds();
      e["few_seeds"] = few_seeds;
      any_few_seeds_ = any_few_seeds_ || few_seeds;
      const std::string mark = few_seeds ? " !" : "";
      intervals_ << std::setw(width_) << c << std::setw(metric_width_) << key << std::setw(kEstimateWidth)
                 << format_estimate(a.mean_ci, m.precision) + mark << std::setw(kEstimateWidth)
                 << format_estimate(a.iqm, m.precision) + mark
                 << (cm.vs_status_quo ? format_estimate(p, 2) + mark : "-") << '\n';
    }
  }

  const Sweep& sweep_;
  const SweepTable& t_;
  nlohmann::json& report_;
  fs::path into_;  // The folder of table.txt, the JSON and the CSV.
  std::ostringstream csv_, table_, intervals_;
  std::vector<const RunMetric*> metrics_, all_metrics_;
  int width_ = 30, metric_width_ = 8;
  bool idle_column_ = true, any_headline_ = false, any_never_aborted_ = false, any_few_seeds_ = false;
  std::string idle_csv_;  // The cell's idle columns, which end its CSV row after the metrics'.
};

std::string write_tables(const Sweep& sweep, const SweepTable& t, nlohmann::json& report, const fs::path& into) {
  return TableWriter(sweep, t, report, into).write();
}

// A percentage of a reference, "30%"; "-" without one.
std::string share_text(double x, double reference) {
  if (!(reference > 0)) return "-";
  std::ostringstream o;
  o << std::fixed << std::setprecision(0) << 100.0 * x / reference << "%";
  return o.str();
}

// One headline cell: the cell's mean with its interval, the status quo's mean, and P(the cell
// does better) with its interval; for hard resets also the cell's share of the status quo's.
// The status quo's own cell, and a figure the status quo has none of: the mean with its interval.
std::string headline_text(const SweepRow& row, const RunMetric& m) {
  const MetricCell& mine = row.metric(m);
  const MetricCell& theirs = row.status_quo->metric(m);
  if (!mine.aggregate) return "-";
  const std::string mark = mine.few_seeds() ? " !" : "";
  std::ostringstream o;
  o << format_estimate(mine.aggregate->mean_ci, m.precision) << mark;
  // the status quo's own cell, or a figure the status quo has none of (reset phases): the cell's alone
  if (&row == row.status_quo || theirs.values.empty()) return o.str();
  const double reference = mean_of(theirs.values);
  if (std::strcmp(m.name, "hard_resets") == 0)
    o << ", " << share_text(mine.aggregate->mean_ci.value, reference) << " ["
      << share_text(mine.aggregate->mean_ci.low, reference) << ", "
      << share_text(mine.aggregate->mean_ci.high, reference) << "]";
  o << std::fixed << std::setprecision(m.precision) << " vs " << reference;
  if (mine.vs_status_quo) o << "; P " << format_estimate(*mine.vs_status_quo, 2) << mark;
  return o.str();
}

// The seeds whose deployed return (the last K evaluations') beats the idle return on the same
// episodes, "2/3"; "-" when the runs do not record idle.
std::string seeds_above_idle(const std::vector<RunSummary>& runs) {
  int above = 0;
  for (const RunSummary& s : runs) {
    if (!s.idle_eval) return "-";
    above += (s.eval_trend ? s.eval_trend->last_k_return : s.final_eval.mean_return) > s.idle_eval->mean_return;
  }
  return std::to_string(above) + "/" + std::to_string(runs.size());
}

// What headline.md's cells mean, after its table.
std::string headline_notes() {
  return "\nEach cell: the mean over seeds with its 95% bootstrap interval; hard resets also as a share of the "
         "status quo's mean (the interval's ends divided by it); \"vs\" the status quo's mean; P: the chance that "
         "a run of the config does better than one of the status quo, with its interval. ! fewer than 3 seeds. "
         "Seeds above idle: the runs whose deployed return (the last evaluations' mean) beats the zero action's on "
         "the same episodes.\n";
}

// headline.md, the table the docs quote: every cell with a status quo to compare with (the
// status quo itself too, against itself, for its idle line), over the experiment's headline
// metrics (its trade-off unless it names them). Empty when nothing compares.
std::string headline_markdown(const Sweep& sweep, const SweepTable& t) {
  const std::vector<std::string>& names = sweep.spec.headline.empty() ? sweep.spec.trade_off : sweep.spec.headline;
  std::ostringstream md;
  md << "| config | runs |";
  for (const std::string& name : names) md << ' ' << run_metric(name).header << " |";
  md << " idle return | seeds above idle |\n|---|---|" << [&] {
    std::string rule;
    for (size_t i = 0; i < names.size() + 2; ++i) rule += "---|";
    return rule;
  }() << '\n';
  bool any = false;
  for (const SweepRow& row : t.rows) {
    if (!row.status_quo || names.empty()) continue;
    any = true;
    md << "| " << row.cell() << " | " << row.runs.size() << " |";
    for (const std::string& name : names) md << ' ' << headline_text(row, run_metric(name)) << " |";
    std::ostringstream idle_text;
    if (row.idle.idle_return) idle_text << std::fixed << std::setprecision(1) << *row.idle.idle_return;
    md << ' ' << (row.idle.idle_return ? idle_text.str() : "-") << " | " << seeds_above_idle(row.runs) << " |\n";
  }
  return any ? md.str() : "";
}

// What the experiment is, for experiment.json and the figures' titles.
nlohmann::json describe_json(const Sweep& sweep) {
  const ExperimentSpec& s = sweep.spec;
  nlohmann::json grid = nlohmann::json::array();
  for (const GridAxis& a : s.grid) grid.push_back({{"key", a.key}, {"values", a.labels}});
  nlohmann::json metrics = nlohmann::json::array();
  for (const auto& m : s.metrics) {
    const RunMetric& metric = run_metric(m);
    metrics.push_back({{"name", metric.name}, {"label", metric.header}, {"doc", metric.doc}});
  }
  int seeds = 0;
  for (const PlannedRun& run : sweep.runs) seeds = std::max(seeds, run.seed + 1);
  int64_t steps = 0;
  if (!sweep.runs.empty())
    steps = load_run_settings(sweep.runs.front().config, sweep.runs.front().overrides).total_steps;
  return {{"name", s.name},
          {"title", s.title},
          {"paper", s.paper},
          {"file", s.file.string()},
          {"tier", sweep.tier ? sweep.tier->name : ""},
          {"tier_description", sweep.tier ? sweep.tier->description : ""},
          {"seeds", seeds},
          {"total_steps", steps},
          {"grid", grid},
          {"metrics", metrics},
          {"trade_off", s.trade_off}};
}

}  // namespace

double sittings_total(const fs::path& out) {
  std::ifstream in(SweepFolder(out).sittings());
  std::string line;
  std::getline(in, line);
  double total = 0;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    if (a != std::string::npos && b != std::string::npos) total += std::atof(line.substr(a + 1, b - a - 1).c_str());
  }
  return total;
}

// Each sitting of the sweep adds a line: the wall time of a tier spread over several sittings. The
// file is written whole each time (its lines so far, then the new one), so that it is never cut short.
void append_stamped_row(const fs::path& file, const std::string& header, const std::string& row) {
  std::ostringstream text;
  if (std::ifstream in(file, std::ios::binary); in) text << in.rdbuf();
  if (text.tellp() <= 0) text << header << '\n';
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  text << stamp << ',' << row << '\n';
  write_file_atomically(file, text.str());
}

double record_sitting(const fs::path& out, double seconds, size_t ran, size_t planned) {
  std::ostringstream row;
  row << std::fixed << std::setprecision(1) << seconds << ',' << ran << ',' << planned;
  append_stamped_row(SweepFolder(out).sittings(), "ended_utc,wall_seconds,runs_made,runs_planned", row.str());
  return sittings_total(out);
}

namespace {

void write_figures(const Sweep& sweep, const SweepTable& t, std::ostream& out) {
  const std::string name = sweep.report_name();
  if (t.run_folders.empty()) return;
  const SweepFolder folder(sweep.out);
  std::vector<std::string> args;
  if (sweep.from_file || !sweep.spec.grid.empty()) {
    args = {"--experiment", folder.report_json(name).string(), "--out", folder.plots().string()};
  } else {
    args = t.run_folders;
    args.insert(args.end(), {"--out", folder.plots().string(), "--compare-only"});
  }
  if (run_plot_script(args, out) == 0)
    out << "\n"
        << (sweep.from_file ? "figures" : "comparison plots") << " in " << folder.plots().string() << ", table in "
        << folder.table().string() << "\n";
}

}  // namespace

std::vector<std::string> report_sweep(const Sweep& sweep, std::ostream& out, const ReportOptions& options) {
  const fs::path into = options.into.empty() ? sweep.out : options.into;
  nlohmann::json report{{"runs", nlohmann::json::array()}, {"groups", nlohmann::json::object()}};
  if (sweep.from_file || !sweep.spec.grid.empty()) {
    report["experiment"] = describe_json(sweep);
    if (options.wall_seconds) report["experiment"]["wall_seconds_all_sittings"] = *options.wall_seconds;
  }
  const SweepTable table = make_sweep_table(sweep, options.exit_codes);
  for (const RunSummary& s : table.summaries) report["runs"].push_back(s);
  out << "\n" << write_tables(sweep, table, report, into);
  const std::string headline = headline_markdown(sweep, table);
  std::error_code ec;
  if (headline.empty())
    fs::remove(SweepFolder(into).headline(), ec);
  else
    write_file_atomically(SweepFolder(into).headline(), headline + headline_notes());
  if (!sweep.spec.paper.empty()) out << "paper: " << sweep.spec.paper << "\n";
  if (options.figures) write_figures(sweep, table, out);
  return table.missing;
}

std::vector<std::string> report_sweep(const Sweep& sweep, const std::vector<int>* exit_codes,
                                      std::optional<double> wall_seconds, bool figures, const fs::path& into) {
  return report_sweep(
      sweep, std::cout,
      ReportOptions{.exit_codes = exit_codes, .wall_seconds = wall_seconds, .figures = figures, .into = into});
}

}  // namespace lnt
