// Deployed evaluation: greedy episodes of the forward policy, averaged.
#include "lnt/trainer/evaluation.hpp"

#include <gtest/gtest.h>

#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::LineEnv;
using testing::ScriptedAgent;

TEST(Evaluation, AveragesReturnsGreedilyOverEpisodesOfTheHorizon) {
  LineEnv env;
  ScriptedAgent away([](float) { return LineEnv::away; });
  const EvalResult r = evaluate(env, away, 4, 3, 7);
  EXPECT_EQ(r.episodes, 3);
  EXPECT_DOUBLE_EQ(r.mean_return, 1 + 2 + 3 + 4);  // the forward reward is the position
  EXPECT_EQ(r.success_rate, 0.0);
  EXPECT_EQ(r.irreversible_rate, 0.0);
  EXPECT_EQ(env.resets, 3);
  EXPECT_EQ(env.steps, 12);
  EXPECT_EQ(away.explored, 0);  // deployed: never exploring
  EXPECT_EQ(away.exploited, 12);
  EXPECT_TRUE(away.observed.empty());  // and never learning
  EXPECT_EQ(away.updates, 0);
}

TEST(Evaluation, CountsIrreversibleEpisodesAndStopsAtTerminalStates) {
  LineEnv env;
  ScriptedAgent fall([](float) { return LineEnv::fall; });
  EXPECT_EQ(evaluate(env, fall, 5, 2, 0).irreversible_rate, 1.0);
  LineEnv env2;
  ScriptedAgent end([](float) { return LineEnv::terminate; });
  evaluate(env2, end, 5, 2, 0);
  EXPECT_EQ(env2.steps, 2);  // one step per episode
}

TEST(Evaluation, NoEpisodesNoSteps) {
  LineEnv env;
  ScriptedAgent away([](float) { return LineEnv::away; });
  const EvalResult r = evaluate(env, away, 5, 0, 0);
  EXPECT_EQ(r.episodes, 0);
  EXPECT_EQ(env.steps, 0);
}

}  // namespace
}  // namespace lnt
