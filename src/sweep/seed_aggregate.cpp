// Aggregates of a metric over seeds, with seeded bootstrap intervals.
#include "lnt/sweep/seed_aggregate.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace lnt {

uint64_t bootstrap_seed(std::string_view key) {
  uint64_t hash = 14695981039346656037ull;
  for (const char c : key) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  return hash;
}

std::optional<SeedAggregate> aggregate_seeds(std::span<const double> values, std::string_view key) {
  if (values.empty()) return std::nullopt;
  SeedAggregate a;
  a.runs = values.size();
  a.mean = mean_of(values);
  if (values.size() > 1) {
    double squares = 0.0;
    for (const double v : values) squares += (v - a.mean) * (v - a.mean);
    a.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  BootstrapOptions options;
  options.seed = bootstrap_seed(key);
  a.mean_ci = bootstrap(values, mean_of, options);
  options.seed = bootstrap_seed(std::string(key) + "|iqm");
  a.iqm = bootstrap(values, interquartile_mean, options);
  return a;
}

std::optional<Estimate> improvement(std::span<const double> x, std::span<const double> y, Better better,
                                    std::string_view key) {
  if (better == Better::neither || x.empty() || y.empty()) return std::nullopt;
  BootstrapOptions options;
  options.seed = bootstrap_seed(key);
  return probability_of_improvement_interval(x, y, better == Better::lower, options);
}

std::string format_estimate(const Estimate& e, int precision) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << e.value << " [" << e.low << ", " << e.high << "]";
  return o.str();
}

nlohmann::json estimate_json(const Estimate& e) { return {{"value", e.value}, {"low", e.low}, {"high", e.high}}; }

nlohmann::json aggregate_json(const SeedAggregate& a) {
  return {{"runs", a.runs},
          {"mean", a.mean},
          {"sd", a.sd},
          {"mean_ci", estimate_json(a.mean_ci)},
          {"iqm", estimate_json(a.iqm)}};
}

std::vector<const RunMetric*> with_eval_trends(const std::vector<const RunMetric*>& metrics) {
  const auto named = [&](const std::string& name) {
    return std::any_of(metrics.begin(), metrics.end(), [&](const RunMetric* m) { return m->name == name; });
  };
  const auto base_of = [](const std::string& name) {
    for (const char* suffix : {"_last_k", "_auc"}) {
      const std::string s = suffix;
      if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
        return name.substr(0, name.size() - s.size());
    }
    return std::string();
  };
  std::vector<const RunMetric*> out;
  for (const RunMetric* m : metrics) {
    const std::string name = m->name;
    const std::string base = base_of(name);
    if ((base == "eval_success" || base == "eval_return") && named(base)) continue;  // placed after its base
    out.push_back(m);
    if (name == "eval_success" || name == "eval_return")
      for (const std::string& companion : {name + "_last_k", name + "_auc"}) out.push_back(find_run_metric(companion));
  }
  return out;
}

IdleComparison compare_with_idle(const std::vector<RunSummary>& runs, const std::string& seed_key) {
  IdleComparison out;
  std::vector<double> idle, deployed;
  for (const RunSummary& s : runs) {
    if (!s.idle_eval) return out;
    idle.push_back(s.idle_eval->mean_return);
    deployed.push_back(s.eval_trend ? s.eval_trend->last_k_return : s.final_eval.mean_return);
  }
  if (idle.empty()) return out;
  out.idle_return = mean_of(idle);
  if (const std::optional<SeedAggregate> a = aggregate_seeds(deployed, seed_key))
    out.beats_idle = beats_idle(a->mean_ci, *out.idle_return);
  return out;
}

}  // namespace lnt
