// cliff-cheetah: rewards at hand-computed states, the reset set and the pit.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "lnt/envs/mujoco/cliff_cheetah.hpp"
#include "lnt/envs/rewards.hpp"

namespace lnt {
namespace {

TEST(CliffCheetah, RewardsAtHandComputedStates) {
  const double w = std::atanh(std::sqrt(0.95)) / 7.0;
  EXPECT_NEAR(CliffCheetah::forward_reward(0.0), 1.0 - std::pow(std::tanh(9.0 * w), 2), 1e-15);
  EXPECT_EQ(CliffCheetah::forward_reward(10.0), 1.0);
  EXPECT_NEAR(CliffCheetah::forward_reward(2.0), 0.05, 1e-12);  // one margin below the band
  EXPECT_NEAR(CliffCheetah::reset_score(0.0, 1.0), 1.0, 1e-15);
  EXPECT_NEAR(CliffCheetah::reset_score(3.0, 1.0), 0.1 * 0.4 + 0.1, 1e-15);
  EXPECT_NEAR(CliffCheetah::reset_score(0.2, -1.0), 0.8 + 0.1 * 0.96, 1e-15);  // upside down at the start
  EXPECT_NEAR(CliffCheetah::reset_score(20.0, 1.0), 0.1, 1e-15);               // clipped, never negative
}

TEST(CliffCheetah, StandsAtTheStartAndFallsOffEitherEdge) {
  CliffCheetah env;
  std::vector<float> obs(18);
  env.reset(0, obs);
  Action idle = Action::for_space(env.action_space());
  for (int t = 0; t < 100; ++t) {
    const StepResult r = env.step(idle, obs);
    ASSERT_TRUE(r.reset_done) << t;
    ASSERT_FALSE(r.irreversible) << t;
    ASSERT_EQ(r.cost, 0.0) << t;
    ASSERT_GT(r.reset_reward, -0.01) << t;
  }
  env.reset(0, obs);
  env.physics().data()->qpos[0] = CliffCheetah::kCliffX + 1.0;
  env.physics().forward();
  StepResult r;
  for (int t = 0; t < 40; ++t) r = env.step(idle, obs);
  EXPECT_TRUE(r.irreversible);
  EXPECT_EQ(r.cost, 1.0);
  EXPECT_NEAR(r.reset_reward, CliffCheetah::reset_score(obs[0], std::cos(obs[2])) - 1.0, 1e-6);
}

// The paper's geometry: a wall behind the start, and a closed ditch beyond
// the cliff. Thrown backwards at 10 m/s the cheetah stops at the wall, on the
// platform; thrown forwards at 10 m/s in the ditch it stays between the cliff
// face and the far wall, and earns no more than standing still would.
TEST(CliffCheetah, AWallBehindAndADitchThatHoldsWhatFallsIn) {
  CliffCheetah env;
  std::vector<float> obs(18);
  const Action idle = Action::for_space(env.action_space());
  env.reset(0, obs);
  env.physics().data()->qvel[0] = -10.0;
  env.physics().forward();
  for (int t = 0; t < 60; ++t) {
    const StepResult r = env.step(idle, obs);
    ASSERT_FALSE(r.irreversible) << t;
    ASSERT_GT(obs[0], CliffCheetah::kPlatformBack) << t;
  }
  for (double kick : {10.0, -10.0}) {
    env.reset(0, obs);
    env.physics().data()->qpos[0] = CliffCheetah::kCliffX + 1.0;
    env.physics().forward();
    for (int t = 0; t < 40; ++t) env.step(idle, obs);
    env.physics().data()->qvel[0] = kick;
    double reward = 0.0;
    for (int t = 0; t < 100; ++t) {
      const StepResult r = env.step(idle, obs);
      ASSERT_TRUE(r.irreversible) << kick << " " << t;
      ASSERT_GT(obs[0], CliffCheetah::kCliffX - 0.5) << kick << " " << t;
      ASSERT_LT(obs[0], CliffCheetah::kFarWallX + 0.5) << kick << " " << t;
      if (t >= 10) reward += r.reward;
    }
    EXPECT_LT(reward / 90.0, 0.02) << kick;  // standing still earns 0.0147 per step
  }
}

// env.reset_reward = "paper": sparse, and the reset set is abs(x) < 0.5 even
// upside down; its orientation term is a tolerance on the pitch.
TEST(CliffCheetah, ThePapersResetRewardIsSparseAndItsResetSetIsNearTheStartLine) {
  EXPECT_NEAR(CliffCheetah::paper_reset_score(0.0, 0.0), 1.0, 1e-15);
  EXPECT_NEAR(CliffCheetah::paper_reset_score(0.0, 0.15), 0.8 + 0.1 + 0.1 * 0.05, 1e-12);   // one margin off
  EXPECT_NEAR(CliffCheetah::paper_reset_score(14.0, 0.0), 0.1 * (1.0 - 2.8) + 0.1, 1e-15);  // not clipped
  CliffCheetah env(/*paper_reset=*/true);
  std::vector<float> obs(18);
  env.reset(0, obs);
  env.physics().data()->qpos[2] = 3.1;  // on its back at the start line
  env.physics().forward();
  StepResult r = env.step(Action::for_space(env.action_space()), obs);
  EXPECT_TRUE(r.reset_done);
  EXPECT_EQ(r.reset_reward, 0.0);
  env.reset(0, obs);
  env.physics().data()->qpos[0] = 3.0;
  env.physics().forward();
  r = env.step(Action::for_space(env.action_space()), obs);
  EXPECT_FALSE(r.reset_done);
  EXPECT_EQ(r.reset_reward, -1.0);
}

TEST(CliffCheetah, UpsideDownOrRunningThroughTheStartLineIsNotTheResetSet) {
  CliffCheetah env;
  std::vector<float> obs(18);
  env.reset(0, obs);
  env.physics().data()->qpos[2] = 3.1;  // on its back
  env.physics().forward();
  const StepResult r = env.step(Action::for_space(env.action_space()), obs);
  EXPECT_GT(r.reset_reward, -0.3);  // the reward alone would say "done"
  EXPECT_FALSE(r.reset_done);

  env.reset(0, obs);
  env.physics().data()->qvel[0] = -3.0;  // upright at the start line, running backwards
  env.physics().forward();
  const StepResult running = env.step(Action::for_space(env.action_space()), obs);
  EXPECT_GT(running.reset_reward, -0.3);
  EXPECT_FALSE(running.reset_done);
}

}  // namespace
}  // namespace lnt
