// Counting failed reset phases against the budget N.
#include "lnt/trainer/reset_attempts.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace lnt {
namespace {

TEST(ResetAttempts, DueAfterNFailuresInARow) {
  for (int64_t n : {1, 2, 4, 8}) {
    ResetAttempts a(n);
    int due = 0;
    for (int i = 0; i < 16; ++i) due += a.record(false);
    EXPECT_EQ(due, 16 / n) << "N = " << n;
  }
}

TEST(ResetAttempts, SuccessClearsTheCount) {
  ResetAttempts a(2);
  EXPECT_FALSE(a.record(false));
  EXPECT_FALSE(a.record(true));
  EXPECT_FALSE(a.record(false));
  EXPECT_EQ(a.failed_in_a_row(), 1);
  EXPECT_TRUE(a.record(false));
  EXPECT_EQ(a.failed_in_a_row(), 0);
}

TEST(ResetAttempts, RejectsABudgetBelowOne) { EXPECT_THROW(ResetAttempts(0), std::invalid_argument); }

}  // namespace
}  // namespace lnt
