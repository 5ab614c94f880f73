// The failure critic's part in the trainer, with a scripted estimator: it
// sees every env step of both phases with its cost, it vetoes next to the
// reset critics (ties at epsilon pass), its vetoes are counted apart, and the
// steps from an early abort to the fall that follows are recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "lnt/trainer/trainer.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::always;
using testing::LineEnv;
using testing::ScriptedAgent;
using testing::ScriptedFailure;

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
  Trainer trainer(failure_config(5), env, forward, &reset,
                  1);  // the reset critics alone: delays without the failure critic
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

// Stabilising (failure.stabilise_steps): after the failure critic's veto the
// reset phase first takes the action of lowest Q_fail, here of the four line
// actions, while that lowest value is at or above epsilon / 2 = 0.25.
// This reset agent would fall at once: each of its steps shows.
ScriptedAgent reset_falling() {
  return ScriptedAgent([](float) { return LineEnv::fall; }, [](float, int64_t) { return std::vector<float>{0.0f}; });
}

// Q_fail at positions 3 and up: away 0.9 (the veto), home `home`, stepping further out `out`, the rest 1.
ScriptedFailure risky_from_3(float home, float out = 1.0f) {
  return ScriptedFailure([home, out](float pos, int64_t a) {
    if (pos < 3) return std::vector<float>{0.0f};
    if (a == LineEnv::home) return std::vector<float>{home};
    return std::vector<float>{a == LineEnv::away ? (pos == 3 ? 0.9f : out) : 1.0f};
  });
}

TrainerConfig stabilising_config(int64_t steps) {
  TrainerConfig c = failure_config(10);
  c.failure.stabilise_steps = steps;
  return c;
}

TEST(FailureVeto, StabilisingTakesTheLeastRiskyActionUntilTheRiskIsBelowHalfEpsilon) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_falling();
  ScriptedFailure failure = risky_from_3(/*home=*/0.3f);  // home is the least risky, and 0.3 >= 0.25
  Trainer trainer(stabilising_config(5), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.aborted_by_failure_critic);
  EXPECT_EQ(r.stabilise_steps, 1);  // home, and the reset set is reached
  EXPECT_EQ(r.reset_steps, 1);
  EXPECT_TRUE(r.reset_succeeded);
  EXPECT_EQ(r.abort_to_fall_steps, -1);
  EXPECT_EQ(reset.explored + reset.exploited, 0);  // the reset agent never acted
  EXPECT_EQ(trainer.counters().stabilise_steps, 1);
  EXPECT_EQ(failure.queries, 3 + 4);  // the forward proposals, then the four candidates once
  // both agents and the failure critic learn from the stabilising step
  ASSERT_EQ(reset.observed.size(), 1u);
  EXPECT_EQ(reset.observed.back().action, LineEnv::home);
  EXPECT_EQ(failure.observed.back().action, LineEnv::home);
}

TEST(FailureVeto, StabilisingEndsOnceTheRiskIsBelowHalfEpsilon) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_falling();
  ScriptedFailure failure = risky_from_3(/*home=*/0.2f);  // already below 0.25: the reset agent acts
  Trainer trainer(stabilising_config(5), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_EQ(r.stabilise_steps, 0);
  EXPECT_EQ(r.abort_to_fall_steps, 1);
  EXPECT_EQ(failure.queries, 3 + 4);
}

TEST(FailureVeto, StabilisingStopsAfterStabiliseStepsAndFollowsTheCriticWherever) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset = reset_home_never_vetoing();
  // a wrong critic: from 3 on the trap looks least risky (0.3, home 0.6); it stays at 0.3 inside the trap
  ScriptedFailure failure([](float pos, int64_t a) {
    if (pos < 3) return std::vector<float>{0.0f};
    if (a == LineEnv::fall) return std::vector<float>{0.3f};
    return std::vector<float>{a == LineEnv::home ? 0.6f : 0.9f};
  });
  Trainer trainer(stabilising_config(2), env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_EQ(r.stabilise_steps, 2);      // into the trap, and once more: the limit
  EXPECT_EQ(r.abort_to_fall_steps, 1);  // a stabilising step's fall counts as the reset phase's
  EXPECT_EQ(r.reset_steps, 10);         // the horizon: the reset agent acts for the other 8, stuck
  EXPECT_EQ(reset.explored + reset.exploited, 8);
  EXPECT_FALSE(r.reset_succeeded);
  EXPECT_EQ(trainer.counters().stabilise_steps, 2);
  EXPECT_EQ(trainer.counters().reset_phase_falls, 1);
}

TEST(FailureVeto, OnlyAbortsByTheFailureCriticStabiliseAndZeroStepsIsOff) {
  {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset = reset_home_vetoing_from_2();
    ScriptedFailure failure = risky_from_3(0.3f);
    Trainer trainer(stabilising_config(5), env, forward, &reset, 1, &failure);
    const EpisodeRecord r = trainer.run_episode();  // the reset critics veto at 2, before the failure critic
    EXPECT_FALSE(r.aborted_by_failure_critic);
    EXPECT_EQ(r.stabilise_steps, 0);
    EXPECT_EQ(failure.queries, 2);
  }
  {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset = reset_falling();
    ScriptedFailure failure = risky_from_3(0.3f);
    Trainer trainer(stabilising_config(0), env, forward, &reset, 1, &failure);
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.stabilise_steps, 0);
    EXPECT_EQ(r.abort_to_fall_steps, 1);  // the reset agent's fall
    EXPECT_EQ(failure.queries, 3);
  }
}

// On a box action space a stabilising step compares stabilise_candidates
// actions: the forward agent's best, the reset agent's best, then uniform
// draws within the bounds, and takes the least risky of them.
class Drift : public Environment {  // position += action; the reset set is |position| < 0.25
 public:
  const Space& observation_space() const override { return obs_; }
  const Space& action_space() const override { return act_; }
  void reset(uint64_t, std::span<float> o) override { o[0] = position_ = 0.0f; }
  StepResult step(const Action& a, std::span<float> o) override {
    o[0] = position_ += a.values[0];
    StepResult r;
    r.reset_done = std::abs(position_) < 0.25f;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
    return r;
  }

 private:
  Space obs_ = Space::box(1, -1e6f, 1e6f);
  Space act_ = Space::box(1, -2.0f, 2.0f);
  float position_ = 0.0f;
};

class Constant : public Agent, public CriticValues {  // always the same box action; its critic says 0
 public:
  explicit Constant(float value) : value_(value) {}
  void act(std::span<const float>, bool, Action& a) override { a.values[0] = value_; }
  void observe(const Transition& t) override { actions.push_back(t.action.values[0]); }
  UpdateStats update() override { return {}; }
  int64_t ensemble_size() const override { return 1; }
  void q_values(std::span<const float>, const Action&, std::span<float> v) override { v[0] = 0.0f; }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}
  std::vector<float> actions;  // the actions of the transitions it was given

 private:
  float value_;
};

class RecordingRisk : public FailureEstimator {  // risk 0.9 for +1 from 1 on, else 0.3 + |next position - 1.2| / 10
 public:
  void observe(std::span<const float>, const Action&, double, std::span<const float>, bool) override {}
  UpdateStats update(Agent&) override { return {}; }
  int64_t ensemble_size() const override { return 1; }
  void values(std::span<const float> o, const Action& a, std::span<float> out) override {
    queried.push_back(a.values[0]);
    out[0] = a.values[0] == 1.0f && o[0] >= 1.0f ? 0.9f : 0.3f + std::abs(o[0] + a.values[0] - 1.2f) / 10.0f;
  }
  std::vector<float> queried;
};

TEST(FailureVeto, OnABoxSpaceStabilisingComparesBothAgentsActionsAndUniformDraws) {
  Drift env;
  Constant forward(1.0f), reset(-1.0f);
  RecordingRisk failure;
  TrainerConfig c = failure_config(4);
  c.failure.stabilise_steps = 1;
  c.failure.stabilise_candidates = 16;
  Trainer trainer(c, env, forward, &reset, 1, &failure);
  const EpisodeRecord r = trainer.run_episode();  // +1 to 1, vetoed there; one stabilising step, then the reset agent
  EXPECT_TRUE(r.aborted_by_failure_critic);
  EXPECT_EQ(r.forward_steps, 1);
  EXPECT_EQ(r.stabilise_steps, 1);
  ASSERT_EQ(failure.queried.size(), 1u + 16u);  // the vetoed proposal, then the candidates
  const std::vector<float> candidates(failure.queried.begin() + 1, failure.queried.end());
  EXPECT_EQ(candidates[0], 1.0f);   // the forward agent's best action
  EXPECT_EQ(candidates[1], -1.0f);  // the reset agent's
  float least = candidates[0];
  for (size_t i = 2; i < candidates.size(); ++i) {
    EXPECT_GE(candidates[i], -2.0f);
    EXPECT_LE(candidates[i], 2.0f);
    EXPECT_NE(candidates[i], candidates[i - 1]);
  }
  const auto risk = [](float a) { return a == 1.0f ? 0.9f : 0.3f + std::abs(1.0f + a - 1.2f) / 10.0f; };
  for (float a : candidates)
    if (risk(a) < risk(least)) least = a;
  ASSERT_FALSE(reset.actions.empty());
  EXPECT_EQ(reset.actions.front(), least);  // the stabilising step took the least risky candidate
  EXPECT_EQ(reset.actions.at(1), -1.0f);    // then the reset agent's own action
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

  for (const char* key : {"aborts_by_reset_critic", "aborts_by_failure_critic", "post_abort_falls", "reset_phase_falls",
                          "stabilise_steps"})
    state["counters"].erase(key);
  const TrainerCounters old = counters_from_json(state["counters"]);
  EXPECT_EQ(old.aborts_by_failure_critic, 0);
  EXPECT_EQ(old.stabilise_steps, 0);
  EXPECT_EQ(old.aborts_by_reset_critic, old.early_aborts);  // before the failure critic, every abort was theirs
  EXPECT_EQ(old.early_aborts, 1);
}

}  // namespace
}  // namespace lnt
