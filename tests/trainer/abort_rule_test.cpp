// The three ensemble abort rules on hand-made values, ties at Q_min included.
#include "lnt/trainer/abort_rule.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace lnt {
namespace {

bool abort_with(AbortRule rule, std::vector<float> q, double q_min = -20.0) {
  return should_abort(rule, q, q_min);
}

TEST(AbortRule, OptimisticAbortsOnlyWhenAllAreBelow) {
  EXPECT_TRUE(abort_with(AbortRule::optimistic, {-21, -25, -100}));
  EXPECT_FALSE(abort_with(AbortRule::optimistic, {-21, -25, -19}));
  EXPECT_FALSE(abort_with(AbortRule::optimistic, {-21, -20, -30}));  // one exactly at Q_min
}

TEST(AbortRule, RealisticAbortsWhenTheMeanIsBelow) {
  EXPECT_TRUE(abort_with(AbortRule::realistic, {-10, -10, -41}));   // mean -20.33
  EXPECT_FALSE(abort_with(AbortRule::realistic, {-10, -10, -40}));  // mean exactly -20
  EXPECT_FALSE(abort_with(AbortRule::realistic, {-5, -50, -5}));    // mean -20
  EXPECT_TRUE(abort_with(AbortRule::realistic, {-5, -50.5, -5}));
}

TEST(AbortRule, PessimisticAbortsWhenAnyIsBelow) {
  EXPECT_TRUE(abort_with(AbortRule::pessimistic, {0, 0, -20.5}));
  EXPECT_FALSE(abort_with(AbortRule::pessimistic, {0, 0, -20}));
  EXPECT_FALSE(abort_with(AbortRule::pessimistic, {-19.9f, -1, -3}));
}

TEST(AbortRule, SingleCriticAllRulesAgree) {
  for (AbortRule r : {AbortRule::optimistic, AbortRule::realistic, AbortRule::pessimistic}) {
    EXPECT_TRUE(abort_with(r, {-20.01f})) << to_string(r);
    EXPECT_FALSE(abort_with(r, {-20.0f})) << to_string(r);
    EXPECT_FALSE(abort_with(r, {-19.99f})) << to_string(r);
  }
}

TEST(AbortRule, Names) {
  EXPECT_EQ(to_string(AbortRule::optimistic), "optimistic");
  EXPECT_EQ(to_string(AbortRule::realistic), "realistic");
  EXPECT_EQ(to_string(AbortRule::pessimistic), "pessimistic");
}

}  // namespace
}  // namespace lnt
