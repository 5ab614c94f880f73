// The aggregates over seeds: the interquartile mean and quantiles against hand
// computation, the seeded bootstrap (identical run to run, stratified, near the
// exact bootstrap distribution, 95% coverage on normal data) and the
// probability of improvement.
#include "lnt/core/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace lnt {
namespace {

TEST(Statistics, MeanAndInterquartileMeanByHand) {
  EXPECT_DOUBLE_EQ(mean_of(std::vector<double>{1, 2, 3, 10}), 4.0);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{4, 1, 3, 2}), 2.5);  // cut one each end: (2 + 3) / 2
  // sorted 1 2 3 5 7 8 9 100: cut two each end, (3 + 5 + 7 + 8) / 4
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{5, 1, 9, 3, 7, 100, 2, 8}), 5.75);
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{1, 2, 30}), 11.0);  // three seeds: nothing cut
  EXPECT_DOUBLE_EQ(interquartile_mean(std::vector<double>{10, 0, 1, 2, 3}),
                   2.0);  // five: one each end, (1 + 2 + 3) / 3
  EXPECT_TRUE(std::isnan(interquartile_mean(std::vector<double>{})));
  EXPECT_TRUE(std::isnan(mean_of(std::vector<double>{})));
}

TEST(Statistics, QuantilesInterpolateBetweenOrderStatistics) {
  const std::vector<double> v{4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile(v, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(quantile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.3), 7.0);
}

TEST(Statistics, ASeededBootstrapIsIdenticalRunToRun) {
  const std::vector<double> v{193, 185, 201, 190, 178};
  const Estimate a = bootstrap(v, interquartile_mean, {2000, 0.95, 11});
  const Estimate b = bootstrap(v, interquartile_mean, {2000, 0.95, 11});
  EXPECT_EQ(a.value, b.value);
  EXPECT_EQ(a.low, b.low);
  EXPECT_EQ(a.high, b.high);
  EXPECT_DOUBLE_EQ(a.value, (185.0 + 190.0 + 193.0) / 3.0);
  EXPECT_LT(a.low, a.value);
  EXPECT_GT(a.high, a.value);
  const Estimate other = bootstrap(v, interquartile_mean, {2000, 0.95, 12});
  EXPECT_TRUE(other.low != a.low || other.high != a.high);
}

TEST(Statistics, OneValueOrNoneGivesAPointOrNothing) {
  const Estimate one = bootstrap(std::vector<double>{3.5}, mean_of);
  EXPECT_EQ(one.value, 3.5);
  EXPECT_EQ(one.low, 3.5);
  EXPECT_EQ(one.high, 3.5);
  EXPECT_TRUE(std::isnan(bootstrap(std::vector<double>{}, mean_of).low));
}

// Each stratum keeps its size in every resample: with one value in the second,
// the pooled mean of {0, 0, 0} and {10} is 2.5 in every resample.
TEST(Statistics, TheBootstrapIsStratified) {
  const Estimate e = stratified_bootstrap({{0, 0, 0}, {10}}, mean_of, {500, 0.95, 3});
  EXPECT_DOUBLE_EQ(e.value, 2.5);
  EXPECT_DOUBLE_EQ(e.low, 2.5);
  EXPECT_DOUBLE_EQ(e.high, 2.5);
  // pooled as one stratum, the mean does vary
  const Estimate pooled = bootstrap(std::vector<double>{0, 0, 0, 10}, mean_of, {500, 0.95, 3});
  EXPECT_LT(pooled.low, pooled.high);
}

// Against the exact bootstrap distribution of the mean of four values: all
// 4^4 = 256 equally likely resamples, enumerated.
TEST(Statistics, TheIntervalApproachesTheExactBootstrapOne) {
  const std::vector<double> v{0, 1, 3, 10};
  std::vector<double> exact;
  for (int i = 0; i < 256; ++i) exact.push_back((v[i & 3] + v[(i >> 2) & 3] + v[(i >> 4) & 3] + v[(i >> 6) & 3]) / 4.0);
  // the exact 10% and 90% quantiles, 1 and 6, lie inside steps of the exact distribution
  // (P(mean <= 0.75) = 19/256, P(mean <= 1) = 32/256; P(mean <= 5.75) = 225/256, P(mean <= 6) = 237/256)
  EXPECT_DOUBLE_EQ(quantile(exact, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(quantile(exact, 0.9), 6.0);
  const Estimate e = bootstrap(v, mean_of, {200000, 0.8, 5});
  EXPECT_DOUBLE_EQ(e.low, 1.0);
  EXPECT_DOUBLE_EQ(e.high, 6.0);
  EXPECT_DOUBLE_EQ(e.value, 3.5);
}

// The 95% interval of the mean of 50 normal draws holds the true mean in 93-97%
// of 1,000 repetitions.
TEST(Statistics, TheNinetyFivePercentIntervalCoversOnNormalData) {
  std::mt19937_64 rng(2021);
  std::normal_distribution<double> normal(1.0, 2.0);
  int covered = 0;
  for (int rep = 0; rep < 1000; ++rep) {
    std::vector<double> sample(50);
    for (double& x : sample) x = normal(rng);
    const Estimate e = bootstrap(sample, mean_of, {1000, 0.95, static_cast<uint64_t>(rep)});
    covered += e.low <= 1.0 && 1.0 <= e.high;
  }
  const double coverage = covered / 1000.0;
  EXPECT_GE(coverage, 0.93);
  EXPECT_LE(coverage, 0.97);
  RecordProperty("coverage", std::to_string(coverage));
}

TEST(Statistics, ProbabilityOfImprovementCountsPairsAndTies) {
  const std::vector<double> x{1, 2, 3}, y{2};
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y, false), 0.5);  // 0 + 1/2 + 1 over 3 pairs
  EXPECT_DOUBLE_EQ(probability_of_improvement(x, y, true), 0.5);
  const std::vector<double> low{10, 12}, high{50, 40, 45};
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, high, true), 1.0);  // fewer hard resets in every pair
  EXPECT_DOUBLE_EQ(probability_of_improvement(low, high, false), 0.0);
  const std::vector<double> a{1, 4}, b{2, 3};
  EXPECT_DOUBLE_EQ(probability_of_improvement(a, b, false), 0.5);  // 1 loses twice, 4 wins twice
  EXPECT_TRUE(std::isnan(probability_of_improvement(std::vector<double>{}, b, false)));

  const Estimate sure = probability_of_improvement_interval(low, high, true, {1000, 0.95, 1});
  EXPECT_DOUBLE_EQ(sure.low, 1.0);
  EXPECT_DOUBLE_EQ(sure.high, 1.0);
  const Estimate mixed = probability_of_improvement_interval(a, b, false, {1000, 0.95, 1});
  EXPECT_DOUBLE_EQ(mixed.value, 0.5);
  EXPECT_LT(mixed.low, 0.5);
  EXPECT_GT(mixed.high, 0.5);
}

}  // namespace
}  // namespace lnt
