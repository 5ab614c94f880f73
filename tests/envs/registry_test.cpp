// The environment registry and a conformance test over every registered environment.
#include "lnt/envs/registry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

TEST(EnvRegistry, BuiltinsAreRegisteredWithTheirHorizons) {
  const EnvRegistry& r = EnvRegistry::global();
  ASSERT_NE(r.find("gridworld-4x4"), nullptr);
  EXPECT_EQ(r.get("gridworld-4x4").default_horizon, 30);
  EXPECT_EQ(r.get("gridworld-8x8").default_horizon, 100);
  EXPECT_TRUE(r.get("gridworld-absorbing-goal").has_tag("gridworld"));
}

TEST(EnvRegistry, UnknownNameListsTheRegisteredOnes) {
  try {
    EnvRegistry::global().get("gridworld-5x5");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("gridworld-5x5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gridworld-4x4"), std::string::npos);
  }
}

TEST(EnvRegistry, DuplicateNamesAreRejected) {
  EnvRegistry r;
  EnvSpec s;
  s.name = "x";
  s.make = [](const EnvConfig&) -> std::unique_ptr<Environment> { return nullptr; };
  r.add(s);
  EXPECT_THROW(r.add(s), std::invalid_argument);
}

TEST(EnvRegistry, MapOnlyWhereAccepted) {
  EnvConfig c;
  c.name = "gridworld-4x4";
  c.map = {"SF", "FG"};
  auto env = make_environment(c);
  EXPECT_EQ(env->observation_space().flat_size(), 4);
}

class Conformance : public ::testing::TestWithParam<std::string> {};

// Determinism, observation shape, bounds and finiteness, reward ranges, and the
// reset reward near its best in the reset set, for every registered environment.
TEST_P(Conformance, EveryRegisteredEnvironment) {
  const EnvSpec& spec = EnvRegistry::global().get(GetParam());
  auto a = spec.make(EnvConfig{spec.name, 0, {}});
  auto b = spec.make(EnvConfig{spec.name, 0, {}});
  const int64_t n = a->observation_space().flat_size();
  std::vector<float> oa(n), ob(n);
  a->reset(5, oa);
  b->reset(5, ob);
  EXPECT_EQ(oa, ob);
  std::mt19937_64 rng(3);
  Action act = Action::for_space(a->action_space());
  const StepResult first = a->step(Action{0, act.values}, oa);  // any first step
  b->step(Action{0, act.values}, ob);
  EXPECT_LE(first.reset_reward, 0.0);
  if (spec.starts_in_reset_set) EXPECT_TRUE(first.reset_done) << "a first idle step leaves the reset set";
  const double lowest_reset_reward = spec.lowest_reset_reward("");  // of the default reset reward
  double best_reset_reward = lowest_reset_reward;
  for (int t = 0; t < 10000; ++t) {
    const Space& space = a->action_space();
    if (space.is_discrete())
      act.index = std::uniform_int_distribution<int64_t>(0, space.n - 1)(rng);
    else
      for (size_t i = 0; i < act.values.size(); ++i)
        act.values[i] = std::uniform_real_distribution<float>(space.low[i], space.high[i])(rng);
    const StepResult ra = a->step(act, oa);
    const StepResult rb = b->step(act, ob);
    ASSERT_EQ(oa, ob) << "step " << t;
    ASSERT_EQ(ra.reward, rb.reward);
    const Space& obs_space = a->observation_space();
    for (size_t i = 0; i < oa.size(); ++i) {
      ASSERT_TRUE(std::isfinite(oa[i]));
      ASSERT_GE(oa[i], obs_space.low[i]);
      ASSERT_LE(oa[i], obs_space.high[i]);
    }
    ASSERT_GE(ra.reset_reward, lowest_reset_reward);
    ASSERT_LE(ra.reset_reward, 0.0);
    ASSERT_TRUE(std::isfinite(ra.reward));
    ASSERT_EQ(ra.failure, nullptr) << "step " << t << ": " << ra.failure;
    ASSERT_GE(ra.reward, spec.reward_low) << "step " << t;
    ASSERT_LE(ra.reward, spec.reward_high) << "step " << t;
    best_reset_reward = std::max(best_reset_reward, ra.reset_reward);
    // the reset set is where the reset reward is near its best (shifted reward above -0.3)
    if (ra.reset_done) ASSERT_GT(ra.reset_reward, spec.reset_done_above);
    if (ra.terminated || t % 100 == 99) {
      a->reset(t, oa);
      b->reset(t, ob);
    }
  }
  // the reset reward is (near) its highest at the start state
  if (spec.starts_in_reset_set) EXPECT_GE(first.reset_reward, best_reset_reward - 0.01);
}

// Where a task has an irreversible state, a scripted fall reaches it.
TEST_P(Conformance, ScriptedFallIsIrreversible) {
  const EnvSpec& spec = EnvRegistry::global().get(GetParam());
  if (!spec.scripted_fall) GTEST_SKIP() << spec.name << " has no irreversible state";
  auto env = spec.make(EnvConfig{spec.name, 0, {}});
  const StepResult last = spec.scripted_fall(*env);
  EXPECT_TRUE(last.irreversible);
  EXPECT_FALSE(last.reset_done);
  EXPECT_EQ(last.failure, nullptr);
}

INSTANTIATE_TEST_SUITE_P(All, Conformance, ::testing::ValuesIn([] {
                           std::vector<std::string> names;
                           for (const auto& s : EnvRegistry::global().all()) names.push_back(s.name);
                           return names;
                         }()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace
}  // namespace lnt
