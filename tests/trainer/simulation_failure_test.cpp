// A step the simulator cannot take: counted, never stored, answered by a hard
// reset, in every mode and in either phase. The environment is a real MuJoCo
// model whose push diverges on command.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>

#include "lnt/envs/mujoco/physics.hpp"
#include "lnt/trainer/trainer.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::ScriptedAgent;

// A box on a slide. Action 0 pushes it with a negligible force, action 1 with
// a force the simulator cannot integrate, action 2 with 100 N. The reset set:
// within 1 mm of the start.
class RunawaySlide : public Environment {
 public:
  RunawaySlide()
      : physics_(Physics::from_xml(R"(
<mujoco>
  <option timestep="0.01"/>
  <worldbody>
    <body><joint name="slide" type="slide" axis="1 0 0"/><geom type="box" size="0.1 0.1 0.1" mass="1"/></body>
  </worldbody>
  <actuator><motor joint="slide" gear="1e30"/></actuator>
</mujoco>)",
                                   "runaway_slide")) {}

  const Space& observation_space() const override { return obs_; }
  const Space& action_space() const override { return act_; }
  void reset(uint64_t, std::span<float> o) override {
    physics_.reset();
    ++resets;
    o[0] = 0.0f;
  }
  StepResult step(const Action& a, std::span<float> o) override {
    const std::vector<double> force{a.index == 1 ? 1e9 : a.index == 2 ? 1e-28 : 1e-31};
    StepResult r;
    if (const SimulationFailure f = physics_.step(force, 1); f != SimulationFailure::none) {
      r.failure = describe(f);
      return r;
    }
    o[0] = static_cast<float>(physics_.data()->qpos[0]);
    r.reset_done = std::abs(physics_.data()->qpos[0]) < 1e-3;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
    return r;
  }
  int64_t resets = 0;

 private:
  Physics physics_;
  Space obs_ = Space::box(1, -1e6f, 1e6f);
  Space act_ = Space::discrete(3);
};

// Takes action 1 on its `fail_at`-th call (1-based), action 0 otherwise.
ScriptedAgent failing_on_call(int64_t fail_at) {
  auto calls = std::make_shared<int64_t>(0);
  return ScriptedAgent([calls, fail_at](float) { return ++*calls == fail_at ? int64_t{1} : int64_t{0}; });
}

TrainerConfig config(Mode mode) {
  TrainerConfig c;
  c.mode = mode;
  c.horizon = 5;
  c.q_min = -10.0;
  c.reset_attempts = 3;
  return c;
}

TEST(SimulationFailure, EndsTheForwardPhaseWithAHardResetAndStoresNothing) {
  for (Mode mode : {Mode::lnt, Mode::status_quo, Mode::forward_only}) {
    RunawaySlide env;
    ScriptedAgent forward = failing_on_call(3), reset = failing_on_call(0);
    Trainer trainer(config(mode), env, forward, &reset, 1);
    const EpisodeRecord first = trainer.run_episode();
    EXPECT_STREQ(first.simulation_failure, "MuJoCo: bad acceleration (unstable simulation)");
    EXPECT_EQ(first.forward_steps, 2);
    EXPECT_FALSE(first.reset_attempted);
    EXPECT_TRUE(first.hard_reset);
    EXPECT_EQ(forward.observed.size(), 2u);  // the failed step is not learned from
    EXPECT_EQ(trainer.counters().simulation_failures, 1);
    EXPECT_EQ(trainer.counters().hard_resets, 1);
    EXPECT_EQ(trainer.counters().env_steps, 3);
    EXPECT_EQ(env.resets, 2);

    const EpisodeRecord second = trainer.run_episode();  // from the hard reset, normally
    EXPECT_EQ(second.simulation_failure, nullptr);
    EXPECT_EQ(second.forward_steps, 5);
    EXPECT_EQ(trainer.counters().simulation_failures, 1);
  }
}

TEST(SimulationFailure, InTheResetPhaseItIsAFailedResetAndAHardReset) {
  RunawaySlide env;
  ScriptedAgent forward([](float) { return int64_t{2}; });  // pushes the box out of the reset set
  ScriptedAgent reset = failing_on_call(1);
  Trainer trainer(config(Mode::lnt), env, forward, &reset, 1);
  const EpisodeRecord first = trainer.run_episode();
  EXPECT_EQ(first.forward_steps, 5);
  EXPECT_TRUE(first.reset_attempted);
  EXPECT_EQ(first.reset_steps, 0);
  EXPECT_FALSE(first.reset_succeeded);
  EXPECT_STREQ(first.simulation_failure, "MuJoCo: bad acceleration (unstable simulation)");
  EXPECT_TRUE(first.hard_reset);  // although 3 failed resets are allowed
  EXPECT_TRUE(reset.observed.empty());
  EXPECT_EQ(trainer.counters().simulation_failures, 1);
  EXPECT_EQ(trainer.counters().hard_resets, 1);
  EXPECT_EQ(trainer.counters().reset_successes, 0);
  EXPECT_EQ(trainer.counters().env_steps, 6);
}

}  // namespace
}  // namespace lnt
