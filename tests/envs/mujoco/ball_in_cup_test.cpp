// ball-in-cup: the rest score and a ball in the cup.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "lnt/envs/mujoco/ball_in_cup.hpp"
#include "lnt/envs/rewards.hpp"

namespace lnt {
namespace {

TEST(BallInCup, RestScoreAndABallInTheCup) {
  EXPECT_EQ(BallInCup::rest_score(BallInCup::kRestState), 1.0);
  std::array<double, 8> far = BallInCup::kRestState;
  far[0] = 0.4;
  EXPECT_NEAR(BallInCup::rest_score(far), 0.8, 1e-15);
  BallInCup env;
  std::vector<float> obs(8);
  env.reset(0, obs);
  Action idle = Action::for_space(env.action_space());
  StepResult r = env.step(idle, obs);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_TRUE(r.reset_done);
  mjData* d = env.physics().data();
  d->qpos[2] = d->qpos[0];
  d->qpos[3] = d->qpos[1] + 0.25 + 0.04;  // 4 cm above the cup's floor
  env.physics().forward();
  r = env.step(idle, obs);
  EXPECT_TRUE(env.ball_in_cup());
  EXPECT_EQ(r.reward, 1.0);
  EXPECT_FALSE(r.reset_done);
}

}  // namespace
}  // namespace lnt
