// Aggregates over seeds that hold up (Agarwal et al., "Deep RL at the Edge of
// the Statistical Precipice", NeurIPS 2021): the mean and the interquartile
// mean, each with a seeded stratified-bootstrap percentile interval, and the
// probability of improvement P(X > Y) between two sets of runs.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace lnt {

// A point estimate and its confidence interval [low, high].
struct Estimate {
  double value = 0.0;
  double low = 0.0;
  double high = 0.0;
};

struct BootstrapOptions {
  int64_t resamples = 2000;  // Bootstrap resamples.
  double confidence = 0.95;  // Coverage of the interval.
  uint64_t seed = 0;         // The same seed gives the same interval, digit for digit.
};

// The mean; NaN for no values.
double mean_of(std::span<const double> values);
// The interquartile mean: the mean after cutting floor(n / 4) values from
// each end of the sorted values (scipy's trim_mean(x, 0.25), which rliable
// uses); NaN for no values.
double interquartile_mean(std::span<const double> values);

using Statistic = double (*)(std::span<const double> values);

// `statistic` of the pooled values with its percentile interval over
// resamples that draw, within each stratum (the runs of one task, say), as
// many values as it has, with replacement. Quantiles interpolate linearly
// between order statistics (numpy's default). No values: all NaN; one value
// per stratum: the interval is the point.
Estimate stratified_bootstrap(const std::vector<std::vector<double>>& strata, Statistic statistic,
                              const BootstrapOptions& options = {});
// The same with one stratum.
Estimate bootstrap(std::span<const double> values, Statistic statistic, const BootstrapOptions& options = {});

// P(X > Y) over every pair (x, y), a tie counting 1/2; with lower_is_better,
// P(X < Y) (hard resets, falls). NaN when either side is empty.
double probability_of_improvement(std::span<const double> x, std::span<const double> y, bool lower_is_better);
// The same with a percentile interval, X and Y resampled each on its own.
Estimate probability_of_improvement_interval(std::span<const double> x, std::span<const double> y, bool lower_is_better,
                                             const BootstrapOptions& options = {});

// The q-quantile (q in [0, 1]) of values, interpolating linearly between
// order statistics; NaN for no values.
double quantile(std::vector<double> values, double q);

}  // namespace lnt
