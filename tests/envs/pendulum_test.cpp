// Pendulum dynamics and rewards against hand-computed steps.
#include "lnt/envs/pendulum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace lnt {
namespace {

constexpr double pi = std::numbers::pi;

StepResult step(Pendulum& p, std::vector<float>& obs, float torque) { return p.step(Action{0, {torque}}, obs); }

TEST(Pendulum, UprightAtRestStaysWithZeroReward) {
  Pendulum p;
  std::vector<float> obs(3);
  p.set_state(0.0, 0.0, obs);
  const StepResult r = step(p, obs, 0.0f);
  EXPECT_DOUBLE_EQ(r.reward, 0.0);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.reset_done);
  EXPECT_FLOAT_EQ(obs[0], 1.0f);
  EXPECT_FLOAT_EQ(obs[2], 0.0f);
}

TEST(Pendulum, HorizontalFallsAsTheEquationsSay) {
  Pendulum p;
  std::vector<float> obs(3);
  p.set_state(pi / 2, 0.0, obs);
  const StepResult r = step(p, obs, 1.0f);
  // reward of the state before the step: -(pi/2)^2 - 0.001 * 1^2
  EXPECT_NEAR(r.reward, -(pi * pi / 4) - 0.001, 1e-12);
  // thdot' = (3 g / 2 l * sin(pi/2) + 3 / (m l^2) * 1) * dt = (15 + 3) * 0.05 = 0.9
  EXPECT_NEAR(obs[2], 0.9, 1e-6);
  EXPECT_NEAR(std::atan2(obs[1], obs[0]), pi / 2 + 0.9 * 0.05, 1e-6);
}

TEST(Pendulum, TorqueAndSpeedAreClipped) {
  Pendulum p;
  std::vector<float> obs(3);
  p.set_state(0.0, 7.9, obs);
  const StepResult r = step(p, obs, 50.0f);  // clipped to 2
  EXPECT_NEAR(r.reward, -(0.1 * 7.9 * 7.9 + 0.001 * 4.0), 1e-9);
  EXPECT_FLOAT_EQ(obs[2], 8.0f);
}

TEST(Pendulum, ResetRewardIsHighestAtRestHangingDown) {
  Pendulum p;
  std::vector<float> obs(3);
  p.set_state(pi, 0.0, obs);
  const StepResult down = step(p, obs, 0.0f);
  EXPECT_TRUE(down.reset_done);
  EXPECT_NEAR(down.reset_reward, 0.0, 1e-12);
  p.set_state(0.0, 0.0, obs);
  const StepResult up = step(p, obs, 0.0f);
  EXPECT_FALSE(up.reset_done);
  EXPECT_NEAR(up.reset_reward, -(pi * pi) / (pi * pi + 6.4), 1e-9);
  EXPECT_FALSE(up.irreversible);
}

TEST(Pendulum, SameSeedSameStartAndStateRoundTrip) {
  Pendulum a, b;
  std::vector<float> oa(3), ob(3);
  a.reset(42, oa);
  b.reset(42, ob);
  EXPECT_EQ(oa, ob);
  b.reset(43, ob);
  EXPECT_NE(oa, ob);
  b.load_state(a.save_state());
  EXPECT_EQ(step(a, oa, 0.5f).reward, step(b, ob, 0.5f).reward);
  EXPECT_EQ(oa, ob);
}

TEST(Pendulum, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * pi / 2), -pi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * pi / 2), pi / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace lnt
