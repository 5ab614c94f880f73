// One metric over the seeds of a config, as the tables, CSV, JSON and
// figures give it: mean and sd, the mean and the interquartile mean with 95%
// bootstrap intervals, and the probability of improvement on another config.
// Each interval's bootstrap seed comes from the names of what it describes,
// so a table is the same digit for digit however often it is made.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/statistics.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/sweep/run_metrics.hpp"

namespace lnt {

struct SeedAggregate {
  size_t runs = 0;
  double mean = 0.0;
  double sd = 0.0;   // Sample standard deviation; 0 for one run.
  Estimate mean_ci;  // The mean with its 95% percentile interval.
  Estimate iqm;      // The interquartile mean with its interval.
};

// A 64-bit FNV-1a hash of `key`: the bootstrap seed of what `key` names.
uint64_t bootstrap_seed(std::string_view key);

// The aggregate of `values` (none: nullopt), resampled with bootstrap_seed(key).
std::optional<SeedAggregate> aggregate_seeds(std::span<const double> values, std::string_view key);

// P(x better than y) in the metric's direction, with its interval; nullopt
// for a metric that is neither better high nor low, or an empty side.
std::optional<Estimate> improvement(std::span<const double> x, std::span<const double> y, Better better,
                                    std::string_view key);

// "v [low, high]" with `precision` decimals.
std::string format_estimate(const Estimate& e, int precision);

// {"value", "low", "high"}.
nlohmann::json estimate_json(const Estimate& e);
// {"runs", "mean", "sd", "mean_ci", "iqm"}.
nlohmann::json aggregate_json(const SeedAggregate& a);

// `metrics`, each of eval_success and eval_return followed by its last-K and
// area-under-the-curve companions (moved there if named elsewhere): what the
// intervals, CSV and JSON cover.
std::vector<const RunMetric*> with_eval_trends(const std::vector<const RunMetric*>& metrics);

// Doing nothing beside a set of runs (the seeds of one config): the mean idle
// return of the runs, and whether their deployed return beats it, by the
// lower end of the 95% interval of the mean over seeds of the last-K deployed
// return (the final one where a run has no trend). Both unset when a run's
// summary has no idle_eval (it predates it). `seed_key` seeds the bootstrap:
// the key of the runs' eval_return_last_k aggregate gives that interval.
struct IdleComparison {
  std::optional<double> idle_return;
  std::optional<bool> beats_idle;
};

IdleComparison compare_with_idle(const std::vector<RunSummary>& runs, const std::string& seed_key);

}  // namespace lnt
