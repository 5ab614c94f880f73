// bipedal-walker: terrain from the seed, the reward per step against values
// computed by hand from the hull's motion, the fall, lidar, the two reset
// rewards and stand_still, and exact state round trips.
#include "lnt/envs/box2d/bipedal_walker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace lnt {
namespace {

using C = BipedalWalkerConstants;

// A PD controller that holds the hips at +-hip and the knees at knee (both
// as observed): a walker under it lands on the start pad and stands.
struct LegHold {
  float kp = 4.0f, kd = 1.0f, hip = 0.35f, knee = 0.8f;
  void operator()(const std::vector<float>& obs, Action& a) const {
    for (size_t leg = 0; leg < 2; ++leg) {
      const size_t at = 4 + 5 * leg;
      a.values[2 * leg] = std::clamp(-kp * (obs[at] - (leg == 0 ? hip : -hip)) - kd * obs[at + 1], -1.0f, 1.0f);
      a.values[2 * leg + 1] = std::clamp(-kp * (obs[at + 2] - knee) - kd * obs[at + 3], -1.0f, 1.0f);
    }
  }
};

TEST(SmoothL1, QuadraticBelowOneLinearAbove) {
  const std::vector<double> zero{0.0, 0.0}, a{0.5, 3.0};
  EXPECT_DOUBLE_EQ(smooth_l1(a, zero), (0.125 + 2.5) / 2.0);
}

TEST(BipedalWalker, TheSeedDecidesTheTerrain) {
  BipedalWalker a(WalkerResetReward::equilibrium), b(WalkerResetReward::equilibrium);
  std::vector<float> oa(24), ob(24);
  a.reset(7, oa);
  b.reset(7, ob);
  EXPECT_EQ(a.terrain(), b.terrain());
  EXPECT_EQ(oa, ob);
  ASSERT_EQ(a.terrain().size(), static_cast<size_t>(C::kTerrainLength));
  // the start pad is flat at the terrain height, then the walk begins
  for (int i = 0; i <= C::kTerrainStartpad; ++i)
    EXPECT_NEAR(a.terrain()[static_cast<size_t>(i)][1], C::kTerrainHeight, 0.05);
  b.reset(8, ob);
  EXPECT_NE(a.terrain(), b.terrain());
}

TEST(BipedalWalker, RewardIsTheShapingDifferenceMinusTorque) {
  BipedalWalker env(WalkerResetReward::equilibrium);
  std::vector<float> obs(24);
  env.reset(1, obs);
  Action a = Action::for_space(env.action_space());
  a.values = {0.5f, -0.5f, 0.5f, -0.5f};
  int checked = 0;
  for (int t = 0; t < 20; ++t, ++checked) {
    const double x0 = env.hull_x(), angle0 = std::abs(obs[0]);
    const StepResult r = env.step(a, obs);
    if (r.terminated) break;
    const double shaping = 130.0 * (env.hull_x() - x0) / C::kScale - 5.0 * (std::abs(obs[0]) - angle0);
    EXPECT_NEAR(r.reward, shaping - 4 * 0.00035 * 80.0 * 0.5, 1e-5) << t;
  }
  EXPECT_EQ(checked, 20);
}

TEST(BipedalWalker, AFallGivesMinusHundredAndEndsTheEpisode) {
  BipedalWalker env(WalkerResetReward::equilibrium);
  std::vector<float> obs(24);
  env.reset(0, obs);
  Action a = Action::for_space(env.action_space());
  a.values = {1.0f, -1.0f, 1.0f, -1.0f};
  StepResult r;
  int t = 0;
  for (; t < 400 && !r.terminated; ++t) r = env.step(a, obs);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(env.game_over());
  EXPECT_EQ(r.reward, -100.0);
  EXPECT_TRUE(r.irreversible);
  EXPECT_EQ(r.cost, 1.0);
  EXPECT_FALSE(r.reset_done);
}

TEST(BipedalWalker, AWalkerStandingStillEarnsNothing) {
  BipedalWalker env(WalkerResetReward::hull_high);
  std::vector<float> obs(24);
  env.reset(4, obs);
  Action a = Action::for_space(env.action_space());
  auto hold = [&] { LegHold{}(obs, a); };
  StepResult r;
  for (int t = 0; t < 150; ++t) {
    hold();
    r = env.step(a, obs);
    ASSERT_FALSE(r.terminated) << t;
  }
  // standing: the reward over 50 steps telescopes to the shaping change minus the torque paid
  const double x0 = env.hull_x(), angle0 = std::abs(obs[0]);
  double reward = 0.0, torque_cost = 0.0;
  for (int t = 0; t < 50; ++t) {
    hold();
    for (float v : a.values) torque_cost += 0.00035 * C::kMotorsTorque * std::abs(v);
    r = env.step(a, obs);
    ASSERT_FALSE(r.terminated) << t;
    reward += r.reward;
    EXPECT_LT(std::abs(obs[2]), 0.1f) << t;  // horizontal and vertical speed near 0
    EXPECT_LT(std::abs(obs[3]), 0.1f) << t;
    EXPECT_GT(env.hull_y(), C::kHullHigh);  // legs straight: fn 2 charges only the tilt
    EXPECT_NEAR(r.reset_reward, -5.0 * std::abs(obs[0]), 1e-6);
  }
  const double shaping = 130.0 * (env.hull_x() - x0) / C::kScale - 5.0 * (std::abs(obs[0]) - angle0);
  EXPECT_NEAR(reward, shaping - torque_cost, 1e-4);
  EXPECT_LT(std::abs(env.hull_x() - x0), 0.2);  // it stays where it landed
}

TEST(BipedalWalker, LidarMeasuresTheDistanceToTheFlatStart) {
  BipedalWalker env(WalkerResetReward::equilibrium);
  std::vector<float> obs(24);
  env.reset(3, obs);
  // ray 0 points straight down onto the flat start pad
  EXPECT_NEAR(obs[14], (env.hull_y() - C::kTerrainHeight) / C::kLidarRange, 0.02);
  for (int i = 14; i < 24; ++i) {
    EXPECT_GE(obs[static_cast<size_t>(i)], 0.0f);
    EXPECT_LE(obs[static_cast<size_t>(i)], 1.0f);
  }
}

TEST(BipedalWalker, TheReportsTwoResetRewards) {
  BipedalWalker high(WalkerResetReward::hull_high);
  std::vector<float> obs(24);
  high.reset(2, obs);
  ASSERT_GT(high.hull_y(), C::kHullHigh);  // it starts high
  EXPECT_NEAR(high.reset_reward(obs), -5.0 * std::abs(obs[0]), 1e-9);
  std::vector<float> tilted = obs;
  tilted[0] = 0.3f;
  EXPECT_NEAR(high.reset_reward(tilted), -1.5, 1e-6);
  EXPECT_FALSE(high.reset_done(tilted));

  BipedalWalker eq(WalkerResetReward::equilibrium);
  eq.reset(2, obs);
  EXPECT_EQ(eq.reset_reward(obs), 0.0);  // the initial observation itself
  std::vector<float> moved = obs;
  moved[0] += 2.0f;  // hull angle 2 rad off: smoothL1 1.5
  EXPECT_NEAR(eq.reset_reward(moved), -1.5, 1e-6);
  EXPECT_FALSE(eq.reset_done(moved));
  // s0 is the first observation: the legs have just snapped onto the start pad
  ASSERT_EQ(obs[8], 1.0f);
  ASSERT_EQ(obs[13], 1.0f);
  EXPECT_TRUE(eq.reset_done(obs));
  moved = obs;
  moved[0] += 0.15f;  // the hull not level
  EXPECT_NEAR(eq.reset_reward(moved), -0.5 * 0.15 * 0.15, 1e-6);
  EXPECT_FALSE(eq.reset_done(moved));
  moved = obs;
  moved[4] += 1.5f;  // both hips 1.5 rad off: each leg costs 1/3
  moved[9] += 1.5f;
  EXPECT_NEAR(eq.reset_reward(moved), -1.0 / 3.0, 1e-6);
  EXPECT_FALSE(eq.reset_done(moved));
  moved[9] = obs[9] + 1.0f;  // the right hip 1 rad off: 1/6, inside the reset set
  EXPECT_NEAR(eq.reset_reward(moved), -1.0 / 6.0, 1e-6);
  EXPECT_TRUE(eq.reset_done(moved));
  moved = obs;
  moved[8] = moved[13] = 0.0f;  // both feet in the air: 1/6 as well, but not standing
  EXPECT_NEAR(eq.reset_reward(moved), -1.0 / 6.0, 1e-6);
  EXPECT_FALSE(eq.reset_done(moved));
}

TEST(BipedalWalker, StandStillAsksForAWalkerAtRest) {
  BipedalWalker env(WalkerResetReward::stand_still);
  std::vector<float> obs(24);
  env.reset(4, obs);
  Action a = Action::for_space(env.action_space());
  // the stiff hold of the test above keeps the walker up but sways it; softer
  // gains, legs nearly straight and close together bring it to rest
  const LegHold soft{1.0f, 0.2f, 0.1f, 1.0f};
  StepResult r;
  for (int t = 0; t < 300; ++t) {
    soft(obs, a);
    r = env.step(a, obs);
    ASSERT_FALSE(r.terminated) << t;
  }
  // at rest: the reward is minus the tilt and the three speeds, all but the tilt near 0
  EXPECT_NEAR(r.reset_reward, -(std::abs(obs[0]) + std::abs(obs[1]) + std::abs(obs[2]) + std::abs(obs[3])), 1e-6);
  EXPECT_GT(r.reset_reward, -0.05);
  for (size_t i = 1; i < 4; ++i) EXPECT_LT(std::abs(obs[i]), 0.001f) << i;
  EXPECT_TRUE(r.reset_done);
  // the stiff hold never comes to rest
  BipedalWalker swaying(WalkerResetReward::stand_still);
  swaying.reset(4, obs);
  int at_rest = 0;
  for (int t = 0; t < 300; ++t) {
    LegHold{}(obs, a);
    at_rest += swaying.step(a, obs).reset_done ? 1 : 0;
  }
  EXPECT_LT(at_rest, 30);
  // each speed and the tilt count up to 1
  std::vector<float> moving = obs;
  moving[0] = 0.05f;
  moving[1] = 0.0f;
  moving[2] = 0.3f;  // walking pace
  moving[3] = -3.0f;
  EXPECT_NEAR(env.reset_reward(moving), -(0.05 + 0.3 + 1.0), 1e-6);
  EXPECT_FALSE(env.reset_done(moving));
  moving[2] = moving[3] = 0.0f;
  EXPECT_TRUE(env.reset_done(moving));
  moving[8] = moving[13] = 0.0f;  // both feet in the air
  EXPECT_FALSE(env.reset_done(moving));
  moving = obs;
  moving[0] = 0.15f;  // the hull not level
  EXPECT_FALSE(env.reset_done(moving));
}

// Into another instance, for a small seed and one above 2^53 (a trainer's hard resets draw 64-bit
// seeds, which a single double would round to another terrain).
TEST(BipedalWalker, SaveAndLoadContinueBitForBit) {
  for (const uint64_t seed : {uint64_t{5}, uint64_t{10307413207671830123ull}}) {
    BipedalWalker env(WalkerResetReward::equilibrium), other(WalkerResetReward::equilibrium);
    std::vector<float> obs(24), a(24), b(24);
    env.reset(seed, obs);
    other.reset(seed + 1, b);
    std::mt19937_64 rng(2);
    Action act = Action::for_space(env.action_space());
    auto random_steps = [&](BipedalWalker& walker, int n, std::vector<float>& o) {
      double sum = 0.0;
      for (int t = 0; t < n; ++t) {
        for (float& v : act.values) v = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
        sum += walker.step(act, o).reward;
      }
      return sum;
    };
    random_steps(env, 30, obs);
    const std::vector<double> saved = env.save_state();
    const std::mt19937_64 rng_saved = rng;
    const double ra = random_steps(env, 40, a);
    other.load_state(saved);
    EXPECT_EQ(other.terrain(), env.terrain()) << "seed " << seed;
    rng = rng_saved;
    const double rb = random_steps(other, 40, b);
    EXPECT_EQ(a, b) << "seed " << seed;
    EXPECT_EQ(ra, rb) << "seed " << seed;
  }
}

// The older layout (the seed as one double) still loads where it is exact, and is refused where
// the double rounded the seed, rather than giving another terrain.
TEST(BipedalWalker, AnOlderStateLoadsOnlyWhereItsSeedIsExact) {
  BipedalWalker env(WalkerResetReward::equilibrium), other(WalkerResetReward::equilibrium);
  std::vector<float> obs(24);
  env.reset(7, obs);
  other.load_state({7.0, 0.1, -0.2, 0.3, -0.4});
  env.reset(7, obs);
  Action act = Action::for_space(env.action_space());
  act.values = {0.1f, -0.2f, 0.3f, -0.4f};
  env.step(act, obs);
  EXPECT_EQ(other.save_state(), env.save_state());
  EXPECT_THROW(other.load_state({1.0307413207671830e19, 0.1, -0.2, 0.3, -0.4}), std::invalid_argument);
  EXPECT_THROW(other.load_state({-1.0, 1.0, 0.1, -0.2, 0.3}), std::invalid_argument);  // a half missing
}

}  // namespace
}  // namespace lnt
