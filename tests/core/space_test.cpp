// Spaces and actions.
#include "lnt/core/space.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace lnt {
namespace {

TEST(Space, DiscreteAndBoxSizes) {
  const Space d = Space::discrete(4);
  EXPECT_TRUE(d.is_discrete());
  EXPECT_EQ(d.flat_size(), 1);
  EXPECT_EQ(d.describe(), "Discrete(4)");
  const Space b = Space::box(3, -1.0f, 1.0f);
  EXPECT_FALSE(b.is_discrete());
  EXPECT_EQ(b.flat_size(), 3);
  EXPECT_EQ(b.describe(), "Box(3)");
  EXPECT_EQ(Action::for_space(b).values.size(), 3u);
  EXPECT_TRUE(Action::for_space(d).values.empty());
}

TEST(Space, AnUnboundedBoxSpansEveryFloat) {
  const Space u = Space::unbounded_box(2);
  EXPECT_EQ(u.flat_size(), 2);
  EXPECT_EQ(u.low, std::vector<float>(2, -std::numeric_limits<float>::infinity()));
  EXPECT_EQ(u.high, std::vector<float>(2, std::numeric_limits<float>::infinity()));
}

TEST(Space, RejectsEmptyOrMismatched) {
  EXPECT_THROW(Space::discrete(0), std::invalid_argument);
  EXPECT_THROW(Space::box({0.0f}, {1.0f, 2.0f}), std::invalid_argument);
}

}  // namespace
}  // namespace lnt
