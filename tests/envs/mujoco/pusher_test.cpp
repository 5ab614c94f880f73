// pusher: its reward and the lost puck.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "lnt/envs/mujoco/pusher.hpp"
#include "lnt/envs/rewards.hpp"

namespace lnt {
namespace {

TEST(Pusher, RewardAndTheLostPuck) {
  EXPECT_EQ(Pusher::push_reward(0.0, 0.0, 0.0), 1.0);
  EXPECT_NEAR(Pusher::push_reward(0.7, 0.7, 0.7), 0.0, 1e-15);
  Pusher env;
  std::vector<float> obs(10);
  env.reset(0, obs);
  Action idle = Action::for_space(env.action_space());
  StepResult r = env.step(idle, obs);
  EXPECT_TRUE(r.reset_done);
  EXPECT_GT(r.reset_reward, -0.02);
  // 15 cm from its start the score can pass 0.7, but the puck is not back
  env.physics().data()->qpos[3] = Pusher::kPuckStart[0] + 0.15;
  env.physics().forward();
  r = env.step(idle, obs);
  EXPECT_GT(r.reset_reward, -0.3);
  EXPECT_FALSE(r.reset_done);
  EXPECT_FALSE(r.irreversible);
  env.physics().data()->qpos[3] = 0.65;
  env.physics().data()->qpos[4] = 0.0;
  env.physics().forward();
  r = env.step(idle, obs);
  EXPECT_TRUE(r.irreversible);
  EXPECT_EQ(r.cost, 1.0);
}

}  // namespace
}  // namespace lnt
