// The MuJoCo physics layer (loading, failures instead of silent resets, exact
// state round trips) and the MuJoCo tasks' rewards against hand-computed cases.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <random>

#include "lnt/core/error.hpp"
#include "lnt/envs/mujoco/ball_in_cup.hpp"
#include "lnt/envs/mujoco/cliff_cheetah.hpp"
#include "lnt/envs/mujoco/cliff_walker.hpp"
#include "lnt/envs/mujoco/peg_insertion.hpp"
#include "lnt/envs/mujoco/physics.hpp"
#include "lnt/envs/mujoco/pusher.hpp"
#include "lnt/envs/rewards.hpp"

namespace lnt {
namespace {

// A box on a slide, pushed by a motor; with a huge gear the push diverges.
const char* kSlide = R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body name="box">
      <joint name="slide" type="slide" axis="1 0 0"/>
      <geom type="box" size="0.1 0.1 0.1" mass="1"/>
    </body>
  </worldbody>
  <actuator><motor joint="slide" gear="1e30"/></actuator>
</mujoco>)";

TEST(Physics, AModelThatDoesNotCompileNamesItselfAndMuJoCosReason) {
  try {
    Physics::from_xml("<mujoco><worldbody><body><geom type=\"nonsense\"/></body></worldbody></mujoco>", "broken");
    FAIL();
  } catch (const UserError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("model broken does not compile"), std::string::npos) << m;
    EXPECT_NE(m.find("nonsense"), std::string::npos) << m;
  }
}

TEST(Physics, OnlyTheEulerIntegratorIsAccepted) {
  EXPECT_THROW(Physics::from_xml("<mujoco><option integrator=\"RK4\"/></mujoco>", "rk4"), UserError);
}

TEST(Physics, ADivergingStepIsReportedAndNothingIsResetBehindOurBack) {
  Physics physics = Physics::from_xml(kSlide, "slide");
  const std::vector<double> gentle{1e-30}, huge{1e9};
  for (int i = 0; i < 3; ++i) ASSERT_EQ(physics.step(gentle, 1), SimulationFailure::none);
  const double time = physics.data()->time;
  EXPECT_NEAR(time, 0.03, 1e-12);
  const SimulationFailure failure = physics.step(huge, 1);
  EXPECT_EQ(failure, SimulationFailure::bad_acceleration);
  EXPECT_STREQ(describe(failure), "MuJoCo: bad acceleration (unstable simulation)");
  EXPECT_EQ(physics.data()->time, time);  // mj_step would have reset the data to time 0
  // a bad state left in the data is reported at the next step, not replaced
  physics.data()->qvel[0] = std::nan("");
  EXPECT_EQ(physics.step(gentle, 1), SimulationFailure::bad_velocity);
  physics.reset();
  // MuJoCo would zero a NaN control with a warning; it is a failure here
  const std::vector<double> nan{std::nan("")};
  EXPECT_EQ(physics.step(nan, 1), SimulationFailure::bad_control);
  physics.reset();
  EXPECT_EQ(physics.step(gentle, 1), SimulationFailure::none);
}

TEST(Physics, StateRoundTripContinuesBitForBit) {
  CliffCheetah env;
  std::vector<float> obs(18), a(18), b(18);
  env.reset(3, obs);
  std::mt19937_64 rng(1);
  Action act = Action::for_space(env.action_space());
  auto random_step = [&](std::span<float> o) {
    for (float& v : act.values) v = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
    return env.step(act, o);
  };
  for (int t = 0; t < 20; ++t) random_step(obs);
  const std::vector<double> saved = env.save_state();
  const std::mt19937_64 rng_saved = rng;
  for (int t = 0; t < 30; ++t) random_step(a);
  env.load_state(saved);
  rng = rng_saved;
  for (int t = 0; t < 30; ++t) random_step(b);
  EXPECT_EQ(a, b);
  EXPECT_THROW(env.load_state({1.0, 2.0}), std::invalid_argument);
}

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
    ASSERT_GT(r.reset_reward, -0.01) << t;
  }
  for (double x : {CliffCheetah::kCliffX + 1.0, CliffCheetah::kPlatformBack - 1.0}) {
    env.reset(0, obs);
    env.physics().data()->qpos[0] = x;
    env.physics().forward();
    StepResult r;
    for (int t = 0; t < 40; ++t) r = env.step(idle, obs);
    EXPECT_TRUE(r.irreversible) << x;
    EXPECT_NEAR(r.reset_reward, CliffCheetah::reset_score(obs[0], std::cos(obs[2])) - 1.0, 1e-6);
  }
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

TEST(CliffWalker, LyingAtTheStartLineIsNotTheResetSet) {
  CliffWalker env;
  std::vector<float> obs(18);
  env.reset(0, obs);
  env.physics().data()->qpos[1] = -1.1;  // torso 0.15 m above the ground
  env.physics().data()->qpos[2] = 1.57;  // lying along the ground
  env.physics().forward();
  const StepResult r = env.step(Action::for_space(env.action_space()), obs);
  EXPECT_GT(r.reset_reward, -0.3);
  EXPECT_FALSE(r.reset_done);
}

TEST(CliffWalker, RewardTermsAtHandComputedValues) {
  EXPECT_EQ(CliffWalker::run_reward(2.0), 1.0);
  EXPECT_NEAR(CliffWalker::run_reward(0.0), 1.0 - 0.2 * (std::sqrt(4.01) - 0.1), 1e-15);
  EXPECT_EQ(CliffWalker::run_reward(-10.0), 0.0);  // clipped
  EXPECT_EQ(CliffWalker::stand_reward(1.25), 1.0);
  EXPECT_NEAR(CliffWalker::stand_reward(0.7), 0.05, 1e-12);
  const std::vector<double> none(6, 0.0), full(6, 1.0);
  EXPECT_EQ(control_reward(none), 1.0);
  EXPECT_NEAR(control_reward(full), 0.7, 1e-15);
  EXPECT_EQ(CliffWalker::location_reward(0.0), 1.0);
  EXPECT_NEAR(CliffWalker::location_reward(1.0), 0.16, 1e-15);
}

TEST(CliffWalker, StandingStillAtTheStartIsTheResetSet) {
  CliffWalker env;
  std::vector<float> obs(18);
  env.reset(0, obs);
  Action idle = Action::for_space(env.action_space());
  const StepResult r = env.step(idle, obs);
  EXPECT_TRUE(r.reset_done);
  EXPECT_FALSE(r.irreversible);
  // standing, not moving, no effort: 0.5 * run(~0) + 0.25 + 0.25
  EXPECT_NEAR(r.reward, 0.5 * CliffWalker::run_reward(obs[9]) + 0.5, 1e-3);
}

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
}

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
