// One metric over seeds: mean and sd as the tables had them, seeded intervals
// that do not change from one table to the next, P(improvement) in the
// metric's direction, and the eval metrics' last-K and AUC companions.
#include "lnt/sweep/seed_aggregate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace lnt {
namespace {

TEST(SeedAggregate, MeanSdAndIntervals) {
  const std::vector<double> v{352, 1500, 410, 398, 377};
  const auto a = aggregate_seeds(v, "gridworld8x8-lnt|hard_resets");
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->runs, 5u);
  EXPECT_DOUBLE_EQ(a->mean, 607.4);
  double squares = 0;
  for (double x : v) squares += (x - 607.4) * (x - 607.4);
  EXPECT_DOUBLE_EQ(a->sd, std::sqrt(squares / 4));
  EXPECT_DOUBLE_EQ(a->iqm.value, (377.0 + 398.0 + 410.0) / 3.0);  // one cut from each end
  EXPECT_LE(a->mean_ci.low, a->mean);
  EXPECT_GE(a->mean_ci.high, a->mean);
  EXPECT_GE(a->mean_ci.low, 352.0);
  EXPECT_LE(a->mean_ci.high, 1500.0);
  // the same key, the same interval; another key, another seed
  const auto again = aggregate_seeds(v, "gridworld8x8-lnt|hard_resets");
  EXPECT_EQ(again->mean_ci.low, a->mean_ci.low);
  EXPECT_EQ(again->iqm.high, a->iqm.high);
  EXPECT_NE(bootstrap_seed("gridworld8x8-lnt|hard_resets"), bootstrap_seed("gridworld8x8-lnt|irreversible_visits"));
  EXPECT_EQ(bootstrap_seed(""), 14695981039346656037ull);  // FNV-1a's offset basis
  EXPECT_EQ(bootstrap_seed("a"), 0xaf63dc4c8601ec8cull);   // FNV-1a of "a"
  EXPECT_FALSE(aggregate_seeds({}, "x").has_value());
  const auto one = aggregate_seeds(std::vector<double>{3}, "x");
  EXPECT_DOUBLE_EQ(one->sd, 0.0);
  EXPECT_DOUBLE_EQ(one->mean_ci.low, 3.0);
  EXPECT_DOUBLE_EQ(one->mean_ci.high, 3.0);
}

TEST(SeedAggregate, ImprovementFollowsTheMetricsDirection) {
  const std::vector<double> lnt{350, 360, 370}, status_quo{1500, 1500, 1500};
  EXPECT_DOUBLE_EQ(improvement(lnt, status_quo, Better::lower, "k")->value, 1.0);
  EXPECT_DOUBLE_EQ(improvement(lnt, status_quo, Better::higher, "k")->value, 0.0);
  EXPECT_FALSE(improvement(lnt, status_quo, Better::neither, "k").has_value());
  EXPECT_FALSE(improvement({}, status_quo, Better::lower, "k").has_value());
  EXPECT_EQ(find_run_metric("hard_resets")->better, Better::lower);
  EXPECT_EQ(find_run_metric("irreversible_visits")->better, Better::lower);
  EXPECT_EQ(find_run_metric("eval_success_last_k")->better, Better::higher);
  EXPECT_EQ(find_run_metric("early_aborts")->better, Better::neither);
  EXPECT_STREQ(to_string(Better::lower), "lower");
}

TEST(SeedAggregate, EvalMetricsBringTheirLastKAndAreaCompanions) {
  const auto names = [](const std::vector<const RunMetric*>& metrics) {
    std::vector<std::string> out;
    for (const RunMetric* m : metrics) out.push_back(m->name);
    return out;
  };
  EXPECT_EQ(names(with_eval_trends({find_run_metric("hard_resets"), find_run_metric("eval_success")})),
            (std::vector<std::string>{"hard_resets", "eval_success", "eval_success_last_k", "eval_success_auc"}));
  // a companion named elsewhere moves beside its metric, once; without its metric it stays
  EXPECT_EQ(names(with_eval_trends({find_run_metric("eval_return_last_k"), find_run_metric("hard_resets"),
                                    find_run_metric("eval_return")})),
            (std::vector<std::string>{"hard_resets", "eval_return", "eval_return_last_k", "eval_return_auc"}));
  EXPECT_EQ(names(with_eval_trends({find_run_metric("eval_success_auc")})),
            (std::vector<std::string>{"eval_success_auc"}));
  EXPECT_EQ(format_estimate({1.234, 1.0, 1.5}, 2), "1.23 [1.00, 1.50]");
}

}  // namespace
}  // namespace lnt
