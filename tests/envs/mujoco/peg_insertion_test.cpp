// peg-insertion: the peg in the hole at the inserted posture.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "lnt/envs/mujoco/peg_insertion.hpp"
#include "lnt/envs/rewards.hpp"

namespace lnt {
namespace {

TEST(PegInsertion, ThePegIsInTheHoleAtTheInsertedPostureAndTheWallsHoldIt) {
  PegInsertion env(PegInsertion::Direction::remove);
  std::vector<float> obs(14);
  env.reset(0, obs);
  const std::vector<double> none(7, 0.0);
  EXPECT_TRUE(env.tip_in_hole());
  EXPECT_NEAR(env.insert_score(none), 0.5 + 0.25 + 0.25 * (1.0 - 0.014), 2e-3);
  Action push = Action::for_space(env.action_space());
  push.values[0] = 2.0f;  // full torque on the shoulder pan: sideways, into a wall
  StepResult r;
  for (int t = 0; t < 10; ++t) r = env.step(push, obs);
  EXPECT_TRUE(env.tip_in_hole());
  EXPECT_EQ(r.failure, nullptr);

  PegInsertion insert(PegInsertion::Direction::insert);
  insert.reset(0, obs);
  EXPECT_FALSE(insert.tip_in_hole());
  EXPECT_NEAR(insert.remove_score(none), 1.0, 0.02);
  Action idle = Action::for_space(insert.action_space());
  r = insert.step(idle, obs);
  EXPECT_TRUE(r.reset_done);
  EXPECT_NEAR(r.reward, insert.insert_score(none), 1e-12);
}

}  // namespace
}  // namespace lnt
