// The three ensemble abort rules on hand-made values, ties at Q_min included,
// and the same rules over failure probabilities, ties at epsilon included.
#include "lnt/core/abort_rule.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace lnt {
namespace {

bool abort_with(AbortRule rule, std::vector<float> q, double q_min = -20.0) { return should_abort(rule, q, q_min); }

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

bool failure_abort_with(AbortRule rule, std::vector<float> p, double epsilon = 0.25) {
  return should_abort_on_failure(rule, p, epsilon);
}

TEST(FailureAbortRule, OptimisticAbortsOnlyWhenAllAreAbove) {
  EXPECT_TRUE(failure_abort_with(AbortRule::optimistic, {0.3f, 0.5f, 0.9f}));
  EXPECT_FALSE(failure_abort_with(AbortRule::optimistic, {0.3f, 0.5f, 0.1f}));
  EXPECT_FALSE(failure_abort_with(AbortRule::optimistic, {0.3f, 0.25f, 0.9f}));  // one exactly at epsilon
}

TEST(FailureAbortRule, RealisticAbortsWhenTheMeanIsAbove) {
  EXPECT_TRUE(failure_abort_with(AbortRule::realistic, {0.0f, 0.0f, 0.78125f}));   // mean 0.2604
  EXPECT_FALSE(failure_abort_with(AbortRule::realistic, {0.0f, 0.0f, 0.75f}));     // mean exactly 0.25
  EXPECT_FALSE(failure_abort_with(AbortRule::realistic, {0.5f, 0.125f, 0.125f}));  // mean exactly 0.25
  EXPECT_TRUE(failure_abort_with(AbortRule::realistic, {0.5f, 0.125f, 0.15625f}));
}

TEST(FailureAbortRule, PessimisticAbortsWhenAnyIsAbove) {
  EXPECT_TRUE(failure_abort_with(AbortRule::pessimistic, {0.0f, 0.0f, 0.2501f}));
  EXPECT_FALSE(failure_abort_with(AbortRule::pessimistic, {0.0f, 0.0f, 0.25f}));
  EXPECT_FALSE(failure_abort_with(AbortRule::pessimistic, {0.1f, 0.2f, 0.24f}));
}

TEST(FailureAbortRule, SingleHeadAllRulesAgreeAndTheBoundsHold) {
  for (AbortRule r : {AbortRule::optimistic, AbortRule::realistic, AbortRule::pessimistic}) {
    EXPECT_TRUE(failure_abort_with(r, {0.26f})) << to_string(r);
    EXPECT_FALSE(failure_abort_with(r, {0.25f})) << to_string(r);
    EXPECT_FALSE(failure_abort_with(r, {0.24f})) << to_string(r);
    EXPECT_FALSE(failure_abort_with(r, {1.0f}, 1.0)) << to_string(r);  // epsilon 1: never
    EXPECT_TRUE(failure_abort_with(r, {1e-6f}, 0.0)) << to_string(r);  // epsilon 0: any risk at all
  }
}

TEST(FailureAbortRule, TheRiskIsTheNumberTheVoteComparesWithEpsilon) {
  const std::vector<float> p{0.2f, 0.8f, 0.8f};
  EXPECT_FLOAT_EQ(failure_risk(AbortRule::optimistic, p), 0.2f);
  EXPECT_NEAR(failure_risk(AbortRule::realistic, p), 0.6, 1e-6);
  EXPECT_FLOAT_EQ(failure_risk(AbortRule::pessimistic, p), 0.8f);
  for (AbortRule r : {AbortRule::optimistic, AbortRule::realistic, AbortRule::pessimistic})
    for (double epsilon : {0.1, 0.2, 0.5, 0.6, 0.7, 0.8, 0.9})
      EXPECT_EQ(should_abort_on_failure(r, p, epsilon), failure_risk(r, p) > epsilon) << to_string(r) << epsilon;
}

TEST(AbortRule, Names) {
  EXPECT_EQ(to_string(AbortRule::optimistic), "optimistic");
  EXPECT_EQ(to_string(AbortRule::realistic), "realistic");
  EXPECT_EQ(to_string(AbortRule::pessimistic), "pessimistic");
}

}  // namespace
}  // namespace lnt
