// lnt compare A B: two sets of runs, metric by metric: mean and
// interquartile mean over seeds with 95% bootstrap intervals, and the
// probability that a run of A does better than one of B.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/sweep/run_metrics.hpp"
#include "lnt/sweep/seed_aggregate.hpp"
#include "lnt/sweep/sweep_table.hpp"
#include "subcommand.hpp"

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {

struct RunSet {
  std::string path;
  std::vector<RunSummary> runs;
  std::vector<std::string> names;
  std::vector<std::string> skipped;  // Unfinished: interrupted or failed.
};

bool is_run_folder(const fs::path& p) {
  std::error_code ec;
  return fs::exists(RunFolder(p).summary(), ec);
}

// The run folders `path` names: itself; the run folders in it; or, in its
// parent, the runs of a sweep cell called so (PATH-seed0, PATH-seed1, ...).
std::vector<fs::path> run_folders(const fs::path& path) {
  std::vector<fs::path> folders;
  std::error_code ec;
  if (is_run_folder(path)) return {path};
  if (fs::is_directory(path, ec)) {
    for (const auto& entry : fs::directory_iterator(path, ec))
      if (entry.is_directory() && is_run_folder(entry.path())) folders.push_back(entry.path());
    if (folders.empty()) throw UserError("'" + path.string() + "' holds no run folder (a folder with a summary.json)");
  } else {
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const std::string prefix = path.filename().string() + "-seed";
    if (fs::is_directory(parent, ec))
      for (const auto& entry : fs::directory_iterator(parent, ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_directory() && name.rfind(prefix, 0) == 0 && is_run_folder(entry.path()))
          folders.push_back(entry.path());
      }
    if (folders.empty())
      throw UserError("no run folder '" + path.string() + "', nor a sweep's runs '" + path.string() + "-seed*'");
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

RunSet read_runs(const std::string& path) {
  RunSet set;
  set.path = path;
  for (const fs::path& folder : run_folders(path)) {
    RunSummary s = read_run_summary(folder);
    if (s.status == RunStatus::failed || s.status == RunStatus::interrupted) {
      set.skipped.push_back(folder.filename().string() + " (" + to_string(s.status) + ")");
      continue;
    }
    set.runs.push_back(std::move(s));
    set.names.push_back(folder.filename().string());
  }
  if (set.runs.empty()) throw UserError("'" + path + "' has no finished run to compare");
  return set;
}

std::vector<double> values_of(const RunSet& set, const RunMetric& m) {
  std::vector<double> out;
  for (const RunSummary& s : set.runs)
    if (const auto v = m.value(s)) out.push_back(*v);
  return out;
}

// What the runs solved: env, T and budget, for a warning when A and B differ.
std::string tasks_of(const RunSet& set) {
  std::vector<std::string> tasks;
  for (const RunSummary& s : set.runs) {
    const std::string t = s.env + " (T " + std::to_string(s.horizon) + ", " + std::to_string(s.total_steps) + " steps)";
    if (std::find(tasks.begin(), tasks.end(), t) == tasks.end()) tasks.push_back(t);
  }
  std::string text;
  for (const auto& t : tasks) text += (text.empty() ? "" : ", ") + t;
  return text;
}

void describe(std::ostream& out, const char* side, const RunSet& set) {
  out << side << ": " << set.path << ": " << set.runs.size() << " run" << (set.runs.size() == 1 ? "" : "s") << " of "
      << tasks_of(set) << "\n";
  if (!set.skipped.empty()) {
    out << "   not finished, left out:";
    for (const auto& s : set.skipped) out << " " << s;
    out << "\n";
  }
}

// The metrics a user named, or the sweep table's with their evaluation trends.
std::vector<const RunMetric*> metrics_named(const std::vector<std::string>& metric_names) {
  std::vector<const RunMetric*> metrics;
  for (const std::string& name : metric_names) {
    const RunMetric* m = find_run_metric(name);
    if (!m) {
      std::string known;
      for (const RunMetric& r : run_metrics()) known += (known.empty() ? "" : ", ") + std::string(r.name);
      throw UserError("unknown metric '" + name + "'; the metrics are " + known);
    }
    metrics.push_back(m);
  }
  if (metrics.empty()) {
    for (const std::string& name : default_table_metrics()) metrics.push_back(find_run_metric(name));
    metrics = with_eval_trends(metrics);
  }
  return metrics;
}

// One line per metric: both sides' means and IQMs with intervals, and P(A better); also into `report`.
void compare_metrics(std::ostream& out, const RunSet& a, const RunSet& b, const std::vector<const RunMetric*>& metrics,
                     nlohmann::json& report) {
  int name_width = 8;
  for (const RunMetric* m : metrics) name_width = std::max(name_width, static_cast<int>(std::strlen(m->name)) + 2);
  constexpr int kEstimate = 28;
  out << "\n95% bootstrap intervals over seeds (" << BootstrapOptions{}.resamples
      << " resamples); P(A better): chance that a run of A does better than one of B\n"
      << std::left << std::setw(name_width) << "metric" << std::setw(kEstimate) << "A mean [95% CI]"
      << std::setw(kEstimate) << "B mean [95% CI]" << std::setw(kEstimate) << "A IQM [95% CI]" << std::setw(kEstimate)
      << "B IQM [95% CI]"
      << "P(A better) [95% CI]\n";
  bool few_seeds = false;
  for (const RunMetric* m : metrics) {
    const std::vector<double> x = values_of(a, *m), y = values_of(b, *m);
    const std::string key = std::string("compare|") + m->name;
    const auto ax = aggregate_seeds(x, key + "|a"), by = aggregate_seeds(y, key + "|b");
    if (!ax && !by) continue;
    const auto p = improvement(x, y, m->better, key + "|a vs b");
    // an interval of fewer than kFewSeeds seeds says little: marked "!", as the sweep's table marks it
    const auto text = [&](const std::optional<SeedAggregate>& s, bool iqm) {
      if (!s) return std::string("-");
      return format_estimate(iqm ? s->iqm : s->mean_ci, m->precision) + (s->runs < kFewSeeds ? " !" : "");
    };
    few_seeds = few_seeds || (ax && ax->runs < kFewSeeds) || (by && by->runs < kFewSeeds);
    out << std::setw(name_width) << m->name << std::setw(kEstimate) << text(ax, false) << std::setw(kEstimate)
        << text(by, false) << std::setw(kEstimate) << text(ax, true) << std::setw(kEstimate) << text(by, true)
        << (p ? format_estimate(*p, 2) : "-") << "\n";
    report["metrics"][m->name] = {{"better", to_string(m->better)},
                                  {"a", ax ? aggregate_json(*ax) : nlohmann::json()},
                                  {"b", by ? aggregate_json(*by) : nlohmann::json()},
                                  {"p_a_better", p ? estimate_json(*p) : nlohmann::json()}};
  }
  if (few_seeds) out << "! fewer than " << kFewSeeds << " seeds: the interval says little\n";
  report["few_seeds"] = few_seeds;
}

// Doing nothing beside each side's deployed return; also into `report`.
void compare_idle(std::ostream& out, const RunSet& a, const RunSet& b, nlohmann::json& report) {
  out << "\n";
  for (const auto& [side, set] : {std::pair<const char*, const RunSet*>{"a", &a}, {"b", &b}}) {
    const IdleComparison idle = compare_with_idle(set->runs, std::string("compare|eval_return_last_k|") + side);
    out << (side[0] == 'a' ? "A" : "B") << ": idle return ";
    if (idle.idle_return && idle.beats_idle)
      out << std::fixed << std::setprecision(1) << *idle.idle_return << "; the deployed return (last K) "
          << (*idle.beats_idle ? "beats idle" : "does not beat idle: not learned") << "\n";
    else
      out << "unknown (summaries from before idle_eval)\n";
    report[side]["idle_return"] = idle.idle_return ? nlohmann::json(*idle.idle_return) : nlohmann::json();
    report[side]["beats_idle"] = idle.beats_idle ? nlohmann::json(*idle.beats_idle) : nlohmann::json();
  }
}

}  // namespace

int run_compare(const std::string& a_path, const std::string& b_path, const std::vector<std::string>& metric_names,
                const std::string& json_out) {
  const std::vector<const RunMetric*> metrics = metrics_named(metric_names);
  const RunSet a = read_runs(a_path), b = read_runs(b_path);
  std::ostringstream out;
  describe(out, "A", a);
  describe(out, "B", b);
  if (tasks_of(a) != tasks_of(b)) out << "warning: A and B ran different tasks or budgets\n";
  nlohmann::json report{{"a", {{"path", a.path}, {"runs", a.names}}},
                        {"b", {{"path", b.path}, {"runs", b.names}}},
                        {"metrics", nlohmann::json::object()}};
  compare_metrics(out, a, b, metrics, report);
  compare_idle(out, a, b, report);
  std::cout << out.str();
  if (!json_out.empty()) write_file_atomically(json_out, report.dump(2) + "\n");
  return 0;
}

namespace {

class CompareCommand : public Subcommand {
 public:
  explicit CompareCommand(CLI::App& app)
      : Subcommand(app.add_subcommand("compare", "two sets of runs: intervals over seeds and P(A better than B)")) {
    command_->add_option("a", a_, "runs A: a run folder, a folder of run folders, or a sweep's DIR/CELL")->required();
    command_->add_option("b", b_, "runs B, the same way")->required();
    command_->add_option("--metric", metrics_, "compare this metric (repeat; default: the sweep table's)");
    command_->add_option("--json", json_, "also write the comparison to this JSON file");
  }
  int run() override { return run_compare(a_, b_, metrics_, json_); }

 private:
  std::string a_, b_, json_;
  std::vector<std::string> metrics_;
};

}  // namespace

std::unique_ptr<Subcommand> add_compare(CLI::App& app) { return std::make_unique<CompareCommand>(app); }

}  // namespace lnt::cli
