// Bootstrap intervals, the interquartile mean and the probability of improvement.
#include "lnt/core/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace lnt {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An index in [0, n) from 53 random bits: the same on every standard library
// (std::uniform_int_distribution is not).
size_t draw(std::mt19937_64& rng, size_t n) {
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::min(n - 1, static_cast<size_t>(unit * static_cast<double>(n)));
}

// A resample of `values` (as many, with replacement) into `out` from `at`.
void resample(std::mt19937_64& rng, std::span<const double> values, std::vector<double>& out, size_t at) {
  for (size_t i = 0; i < values.size(); ++i) out[at + i] = values[draw(rng, values.size())];
}

Estimate interval(double value, std::vector<double> replicates, double confidence) {
  const double tail = 0.5 * (1.0 - confidence);
  return {value, quantile(replicates, tail), quantile(std::move(replicates), 1.0 - tail)};
}

}  // namespace

double mean_of(std::span<const double> values) {
  if (values.empty()) return kNaN;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double interquartile_mean(std::span<const double> values) {
  if (values.empty()) return kNaN;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const size_t cut = sorted.size() / 4;
  return mean_of(std::span<const double>(sorted).subspan(cut, sorted.size() - 2 * cut));
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

Estimate stratified_bootstrap(const std::vector<std::vector<double>>& strata, Statistic statistic,
                              const BootstrapOptions& options) {
  std::vector<double> pooled;
  for (const auto& s : strata) pooled.insert(pooled.end(), s.begin(), s.end());
  if (pooled.empty()) return {kNaN, kNaN, kNaN};
  const double value = statistic(pooled);
  std::mt19937_64 rng(options.seed);
  std::vector<double> replicates(static_cast<size_t>(options.resamples)), drawn(pooled.size());
  for (double& r : replicates) {
    size_t at = 0;
    for (const auto& s : strata) {
      resample(rng, s, drawn, at);
      at += s.size();
    }
    r = statistic(drawn);
  }
  return interval(value, std::move(replicates), options.confidence);
}

Estimate bootstrap(std::span<const double> values, Statistic statistic, const BootstrapOptions& options) {
  return stratified_bootstrap({std::vector<double>(values.begin(), values.end())}, statistic, options);
}

double probability_of_improvement(std::span<const double> x, std::span<const double> y, bool lower_is_better) {
  if (x.empty() || y.empty()) return kNaN;
  double wins = 0.0;
  for (double a : x)
    for (double b : y) wins += a == b ? 0.5 : ((lower_is_better ? a < b : a > b) ? 1.0 : 0.0);
  return wins / static_cast<double>(x.size() * y.size());
}

Estimate probability_of_improvement_interval(std::span<const double> x, std::span<const double> y, bool lower_is_better,
                                             const BootstrapOptions& options) {
  const double value = probability_of_improvement(x, y, lower_is_better);
  if (std::isnan(value)) return {kNaN, kNaN, kNaN};
  std::mt19937_64 rng(options.seed);
  std::vector<double> replicates(static_cast<size_t>(options.resamples)), xs(x.size()), ys(y.size());
  for (double& r : replicates) {
    resample(rng, x, xs, 0);
    resample(rng, y, ys, 0);
    r = probability_of_improvement(xs, ys, lower_is_better);
  }
  return interval(value, std::move(replicates), options.confidence);
}

}  // namespace lnt
