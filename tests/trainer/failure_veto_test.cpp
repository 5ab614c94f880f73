// The failure critic's part in the trainer, with a scripted estimator: it
// sees every env step of both phases with its cost, it vetoes next to the
// reset critics (ties at epsilon pass), its vetoes are counted apart, and the
// steps from an early abort to the fall that follows are recorded.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "lnt/trainer/trainer.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::LineEnv;
using testing::ScriptedAgent;
using testing::ScriptedFailure;
using testing::always;

TrainerConfig failure_config(int64_t horizon, double epsilon = 0.5, int64_t abort_starts = 0) {
  TrainerConfig c;
  c.mode = Mode::lnt;
  c.horizon = horizon;
  c.q_min = -10.0;
  c.failure.epsilon = epsilon;
  c.failure.abort_starts = abort_starts;
  return c;
}

// A reset critic that never vetoes (Q_reset 0 > Q_min = -10), and one that vetoes from position 2 on.
ScriptedAgent reset_home_never_vetoing() {
  return ScriptedAgent([](float) { return LineEnv::home; }, [](float, int64_t) { return std::vector<float>{0.0f}; });
}
ScriptedAgent reset_home_vetoing_from_2() {
  return ScriptedAgent([](float) { return LineEnv::home; },
                       [](float pos, int64_t) { return std::vector<float>{pos >= 2 ? -11.0f : -9.0f}; });
}

// Q_fail: `high` from position `from` on, 0 before.
ScriptedFailure failure_from(float from, float high = 0.9f) {
  return ScriptedFailure([from, high](float pos, int64_t) { return std::vector<float>{pos >= from ? high : 0.0f}; });
}

TEST(FailureVeto, TheFailureCriticAbortsWhereTheResetCriticsWouldNotAndIsCountedApart) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_never_vetoing();
  ScriptedFailure failure = failure_from(3);
  Trainer trainer(failure_config(10), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.early_abort);
  EXPECT_TRUE(r.aborted_by_failure_critic);
  EXPECT_FALSE(r.aborted_by_reset_critic);
  EXPECT_EQ(r.forward_steps, 3);  // away x3, then Q_fail(3, away) = 0.9 > 0.5
  EXPECT_EQ(r.reset_steps, 1);
  EXPECT_EQ(trainer.counters().early_aborts, 1);
  EXPECT_EQ(trainer.counters().aborts_by_failure_critic, 1);
  EXPECT_EQ(trainer.counters().aborts_by_reset_critic, 0);
  EXPECT_EQ(failure.queries, 3);  // every forward proposal but the one at the start, none in the reset phase
}

TEST(FailureVeto, WhenBothVetoTheAbortCountsForBoth) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_vetoing_from_2();
  ScriptedFailure failure = failure_from(2);
  Trainer trainer(failure_config(10), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_EQ(r.forward_steps, 2);
  EXPECT_TRUE(r.aborted_by_failure_critic);
  EXPECT_TRUE(r.aborted_by_reset_critic);
  EXPECT_EQ(trainer.counters().early_aborts, 1);
  EXPECT_EQ(trainer.counters().aborts_by_failure_critic, 1);
  EXPECT_EQ(trainer.counters().aborts_by_reset_critic, 1);
}

TEST(FailureVeto, TheResetCriticsStillVetoAloneAndAValueAtEpsilonPasses) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_vetoing_from_2();
  ScriptedFailure failure = failure_from(0, 0.5f);  // exactly epsilon everywhere: safe
  Trainer trainer(failure_config(10, 0.5), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_EQ(r.forward_steps, 2);
  EXPECT_TRUE(r.aborted_by_reset_critic);
  EXPECT_FALSE(r.aborted_by_failure_critic);
  EXPECT_EQ(trainer.counters().aborts_by_failure_critic, 0);
  EXPECT_EQ(trainer.counters().aborts_by_reset_critic, 1);
}

TEST(FailureVeto, TheKHeadsVoteAsTheFailureRuleSays) {
  for (const auto& [rule, abort] : {std::pair{AbortRule::optimistic, false}, std::pair{AbortRule::realistic, true},
                                    std::pair{AbortRule::pessimistic, true}}) {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset = reset_home_never_vetoing();
    // mean 0.6 > 0.5, one head 0.2 below it
    ScriptedFailure failure([](float, int64_t) { return std::vector<float>{0.2f, 0.8f, 0.8f}; }, 3);
    TrainerConfig c = failure_config(4);
    c.failure.abort_rule = rule;
    Trainer trainer(c, env, forward, &reset, 1, &failure);
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.early_abort, abort) << to_string(rule);
    EXPECT_EQ(r.forward_steps, abort ? 1 : 4) << to_string(rule);  // no veto at the start: see below
  }
}

// At the start (in the reset set) an abort has nothing to undo: the failure
// critic is not asked there, and the run cannot stall on its veto.
TEST(FailureVeto, NoFailureVetoInTheResetSet) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_never_vetoing();
  ScriptedFailure failure = failure_from(0);  // would veto everything
  TrainerConfig c = failure_config(5);
  c.stall_limit = 3;
  Trainer trainer(c, env, forward, &reset, 1, &failure);
  for (int e = 0; e < 5; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.forward_steps, 1) << e;  // from the start, then vetoed at position 1
    EXPECT_TRUE(r.aborted_by_failure_critic) << e;
    EXPECT_TRUE(r.reset_succeeded) << e;
  }
  EXPECT_EQ(failure.queries, 5);
  EXPECT_FALSE(trainer.stalled());
}

TEST(FailureVeto, NoVetoBeforeAbortStartsEnvSteps) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_never_vetoing();
  ScriptedFailure failure = failure_from(0);  // would veto everything
  Trainer trainer(failure_config(3, 0.5, /*abort_starts=*/5), env, forward, &reset, 1, &failure);
  const EpisodeRecord first = trainer.run_episode();  // steps 0-2: no veto; then one reset step home
  EXPECT_FALSE(first.early_abort);
  EXPECT_EQ(first.forward_steps, 3);
  EXPECT_EQ(first.reset_steps, 1);
  EXPECT_EQ(failure.queries, 0);
  const EpisodeRecord second = trainer.run_episode();  // 4 env steps so far: one more step, then vetoed
  EXPECT_EQ(second.forward_steps, 1);
  EXPECT_TRUE(second.aborted_by_failure_critic);
  EXPECT_EQ(failure.queries, 1);
}

TEST(FailureVeto, ItLearnsFromEveryEnvStepOfBothAgentsWithItsCost) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::fall; }, [](float, int64_t) { return std::vector<float>{0.0f}; });
  ScriptedFailure failure = failure_from(2);
  Trainer trainer(failure_config(3), env, forward, &reset, 1, &failure);
  trainer.run_episode();  // away, away, veto; the reset agent falls: fall, then stuck for 2 steps
  ASSERT_EQ(failure.observed.size(), 5u);
  EXPECT_EQ(failure.updates, 5);
  const std::vector<double> costs{0, 0, 1, 1, 1};
  const std::vector<int64_t> actions{LineEnv::away, LineEnv::away, LineEnv::fall, LineEnv::fall, LineEnv::fall};
  for (size_t i = 0; i < costs.size(); ++i) {
    EXPECT_EQ(failure.observed[i].cost, costs[i]) << i;
    EXPECT_EQ(failure.observed[i].action, actions[i]) << i;
    EXPECT_FALSE(failure.observed[i].terminal) << i;
  }
  EXPECT_EQ(failure.observed[1].observation, 1.0f);
  EXPECT_EQ(failure.observed[1].next_observation, 2.0f);
}

TEST(FailureVeto, TheStepsFromAnAbortToTheFallThatFollowsAreRecorded) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  // the reset agent goes further away once, then falls
  ScriptedAgent reset([](float pos) { return pos < 3 ? LineEnv::away : LineEnv::fall; },
                      [](float pos, int64_t) { return std::vector<float>{pos >= 2 ? -11.0f : -9.0f}; });
  Trainer trainer(failure_config(5), env, forward, &reset, 1);  // the reset critics alone: delays without the failure critic
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.early_abort);
  EXPECT_EQ(r.abort_to_fall_steps, 2);  // away to 3, then the fall
  EXPECT_TRUE(r.hard_reset);
  EXPECT_EQ(trainer.counters().post_abort_falls, 1);
  EXPECT_EQ(trainer.counters().reset_phase_falls, 1);
  EXPECT_EQ(trainer.counters().irreversible_visits, 1);
}

TEST(FailureVeto, AResetPhaseWithoutAFallRecordsNoDelay) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_vetoing_from_2();
  Trainer trainer(failure_config(5), env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.early_abort);
  EXPECT_EQ(r.abort_to_fall_steps, -1);
  EXPECT_EQ(trainer.counters().post_abort_falls, 0);
}

TEST(FailureVeto, AFailureEstimatorNeedsLntMode) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedFailure failure = failure_from(0);
  TrainerConfig c = failure_config(5);
  c.mode = Mode::status_quo;
  EXPECT_THROW(Trainer(c, env, forward, nullptr, 1, &failure), std::invalid_argument);
}

TEST(FailureVeto, TheNewCountersRoundTripAndOlderCheckpointsReadAsZero) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_never_vetoing();
  ScriptedFailure failure = failure_from(3);
  Trainer trainer(failure_config(10), env, forward, &reset, 1, &failure);
  trainer.run_episode();
  nlohmann::json state = trainer.state();
  Trainer restored(failure_config(10), env, forward, &reset, 1, &failure);
  restored.load_state(state);
  EXPECT_EQ(restored.counters().aborts_by_failure_critic, 1);
  EXPECT_EQ(restored.counters().aborts_by_reset_critic, 0);

  for (const char* key : {"aborts_by_reset_critic", "aborts_by_failure_critic", "post_abort_falls", "reset_phase_falls"})
    state["counters"].erase(key);
  const TrainerCounters old = counters_from_json(state["counters"]);
  EXPECT_EQ(old.aborts_by_failure_critic, 0);
  EXPECT_EQ(old.aborts_by_reset_critic, old.early_aborts);  // before the failure critic, every abort was theirs
  EXPECT_EQ(old.early_aborts, 1);
}

}  // namespace
}  // namespace lnt
