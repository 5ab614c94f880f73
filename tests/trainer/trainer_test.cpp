// Exact counts of early aborts, reset attempts and hard resets with scripted
// agents on a scripted environment.
#include "lnt/trainer/trainer.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <memory>
#include <utility>

#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::always;
using testing::LineEnv;
using testing::ScriptedAgent;

TrainerConfig config(Mode mode, int64_t horizon, int64_t attempts = 1) {
  TrainerConfig c;
  c.mode = mode;
  c.horizon = horizon;
  c.q_min = -10.0;
  c.reset_attempts = attempts;
  return c;
}

// One reset critic value: below Q_min = -10 from position 2 on, above it before.
std::vector<float> vetoes_from_position_2(float position) { return {position >= 2 ? -11.0f : -9.0f}; }

class ResetBudget : public ::testing::TestWithParam<int64_t> {};

// The reset agent never gets home: a hard reset every N episodes exactly.
TEST_P(ResetBudget, HardResetAfterNFailedResetPhases) {
  const int64_t n = GetParam();
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::away);
  Trainer trainer(config(Mode::lnt, 5, n), env, forward, &reset, 1);
  for (int e = 1; e <= 8; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.forward_steps, 5);
    EXPECT_EQ(r.reset_steps, 5);
    EXPECT_TRUE(r.reset_attempted);
    EXPECT_FALSE(r.reset_succeeded);
    EXPECT_EQ(r.hard_reset, e % n == 0) << "episode " << e;
  }
  const TrainerCounters& c = trainer.counters();
  EXPECT_EQ(c.episodes, 8);
  EXPECT_EQ(c.reset_attempts, 8);
  EXPECT_EQ(c.reset_successes, 0);
  EXPECT_EQ(c.hard_resets, 8 / n);
  EXPECT_EQ(c.early_aborts, 0);
  EXPECT_EQ(c.env_steps, 8 * 10);
  EXPECT_EQ(c.forward_steps, 8 * 5);
  EXPECT_EQ(c.reset_steps, 8 * 5);
  EXPECT_EQ(c.full_episodes, 8);  // every forward episode ran its T = 5 steps
  EXPECT_EQ(c.first_step_vetoes, 0);
  EXPECT_EQ(env.resets, 1 + 8 / n);  // the initial placement is not a hard reset
}

INSTANTIATE_TEST_SUITE_P(N, ResetBudget, ::testing::Values(1, 2, 4));

// Between hard resets the system goes on from where it was.
TEST(Trainer, WithoutHardResetTheNextEpisodeStartsWhereTheLastEnded) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::away);
  Trainer trainer(config(Mode::lnt, 3, 4), env, forward, &reset, 1);
  trainer.run_episode();
  EXPECT_EQ(env.position(), 6);
  trainer.run_episode();
  EXPECT_EQ(env.position(), 12);
  trainer.run_episode();
  trainer.run_episode();  // fourth failure: hard reset
  EXPECT_EQ(env.position(), 0);
}

// A success in between clears the count of failed attempts.
TEST(Trainer, SuccessfulResetClearsTheFailedAttempts) {
  LineEnv env;
  int phase = 0;  // the reset agent fails twice, succeeds once, then fails
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([&](float) { return phase == 2 ? LineEnv::home : LineEnv::away; });
  Trainer trainer(config(Mode::lnt, 2, 3), env, forward, &reset, 1);
  std::vector<bool> hard;
  for (phase = 0; phase < 7; ++phase) hard.push_back(trainer.run_episode().hard_reset);
  // failures at 0, 1; success at 2; failures at 3, 4, 5 -> hard reset after 5; failure at 6
  EXPECT_EQ(hard, (std::vector<bool>{false, false, false, false, false, true, false}));
  EXPECT_EQ(trainer.counters().reset_successes, 1);
  EXPECT_EQ(trainer.counters().hard_resets, 1);
}

TEST(Trainer, ResetPhaseStopsAsSoonAsTheResetSetIsReached) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::home);
  Trainer trainer(config(Mode::lnt, 5), env, forward, &reset, 1);
  for (int e = 0; e < 4; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.reset_steps, 1);
    EXPECT_TRUE(r.reset_succeeded);
    EXPECT_FALSE(r.hard_reset);
  }
  EXPECT_EQ(trainer.counters().hard_resets, 0);
  EXPECT_EQ(trainer.counters().reset_successes, 4);
  // the reset agent learns from its own steps, terminal on reaching the reset set
  ASSERT_EQ(reset.observed.size(), 4u);
  EXPECT_TRUE(reset.observed[0].terminal);
  EXPECT_EQ(reset.observed[0].reward, 0.0);
}

// The reset critic vetoes stepping away from position 2 and beyond.
TEST(Trainer, EarlyAbortVetoesTheActionWhichIsNeverExecuted) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; },
                      [](float pos, int64_t) { return vetoes_from_position_2(pos); });
  Trainer trainer(config(Mode::lnt, 10), env, forward, &reset, 1);
  for (int e = 0; e < 3; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_TRUE(r.early_abort);
    EXPECT_EQ(r.forward_steps, 2);  // away, away, then the third proposal is vetoed
    EXPECT_EQ(r.reset_steps, 1);
    EXPECT_TRUE(r.reset_succeeded);
  }
  EXPECT_EQ(trainer.counters().early_aborts, 3);
  EXPECT_EQ(trainer.counters().hard_resets, 0);
  EXPECT_EQ(trainer.counters().first_step_vetoes, 0);  // each was vetoed at its third step
  EXPECT_EQ(trainer.counters().full_episodes, 0);
  EXPECT_EQ(env.steps, 3 * 3);
  // the vetoed action is not stored: the forward agent saw only executed steps, none terminal
  ASSERT_EQ(forward.observed.size(), 6u);
  for (const auto& t : forward.observed) EXPECT_FALSE(t.terminal);
  // per episode three forward proposals, and the reset phase's first action once (the phase record's Q)
  EXPECT_EQ(reset.q_queries, 3 * (3 + 1));
}

TEST(Trainer, AbortAtTheResetStateNeedsNoResetStepsAndStallsAfterTheLimit) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, [](float, int64_t) { return std::vector<float>{-50.0f}; });
  TrainerConfig c = config(Mode::lnt, 10);
  c.stall_limit = 4;
  Trainer trainer(c, env, forward, &reset, 1);
  for (int e = 0; e < 3; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.forward_steps + r.reset_steps, 0);
    EXPECT_TRUE(r.reset_succeeded);
    EXPECT_FALSE(trainer.stalled());
  }
  trainer.run_episode();
  EXPECT_TRUE(trainer.stalled());
  EXPECT_EQ(trainer.counters().first_step_vetoes, 4);  // no forward practice at all
  EXPECT_EQ(trainer.counters().full_episodes, 0);
  EXPECT_EQ(trainer.counters().hard_resets, 0);
  EXPECT_EQ(reset.updates, 0);  // update_when_idle is off
}

// Stuck away from a fresh start (a step was taken since the last hard reset):
// stall_limit vetoed episodes give a hard reset; at the fresh start the run stalls.
TEST(Trainer, AStallAwayFromAFreshStartIsAnsweredWithAHardReset) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::home);  // stays at 0, the reset set
  auto queries = std::make_shared<int>(0);
  ScriptedAgent reset([](float) { return LineEnv::home; },
                      [queries](float, int64_t) { return std::vector<float>{++*queries == 1 ? 0.0f : -50.0f}; });
  TrainerConfig c = config(Mode::lnt, 10);
  c.stall_limit = 3;
  Trainer trainer(c, env, forward, &reset, 1);
  const EpisodeRecord first = trainer.run_episode();  // one step, then vetoed
  EXPECT_EQ(first.forward_steps, 1);
  EXPECT_FALSE(first.hard_reset);
  for (int e = 0; e < 2; ++e) EXPECT_FALSE(trainer.run_episode().hard_reset);
  const EpisodeRecord third = trainer.run_episode();  // the third without a step
  EXPECT_TRUE(third.hard_reset);
  EXPECT_TRUE(third.stall_hard_reset);
  EXPECT_EQ(trainer.counters().stall_hard_resets, 1);
  EXPECT_EQ(trainer.counters().hard_resets, 1);
  EXPECT_FALSE(trainer.stalled());
  for (int e = 0; e < 3; ++e) EXPECT_FALSE(trainer.run_episode().hard_reset);
  EXPECT_TRUE(trainer.stalled());  // vetoed at the fresh start: nothing a person can do
  EXPECT_EQ(trainer.counters().hard_resets, 1);
}

// With update_when_idle, each episode without an env step gives the reset agent
// one update (from replay), and only the reset agent.
TEST(Trainer, UpdateWhenIdleUpdatesTheResetAgentOncePerEpisodeWithoutASingleStep) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, [](float, int64_t) { return std::vector<float>{-50.0f}; });
  TrainerConfig c = config(Mode::lnt, 10);
  c.update_when_idle = true;
  Trainer trainer(c, env, forward, &reset, 1);
  for (int e = 0; e < 5; ++e) trainer.run_episode();
  EXPECT_EQ(trainer.counters().env_steps, 0);
  EXPECT_EQ(reset.updates, 5);
  EXPECT_EQ(forward.updates, 0);
}

// The forward agent always explores in training; the reset agent explores in
// reset phases unless explore_in_reset is off and its warm-up is over; then it
// takes its best action.
TEST(Trainer, TheResetAgentTakesItsBestActionInResetPhasesWhenItIsNotToExploreThere) {
  for (const auto [explore, warm] : {std::pair{true, true}, {true, false}, {false, true}, {false, false}}) {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset([](float) { return LineEnv::home; },
                        [](float pos, int64_t) { return vetoes_from_position_2(pos); });
    reset.warm = warm;
    TrainerConfig c = config(Mode::lnt, 10);
    c.explore_in_reset = explore;
    Trainer trainer(c, env, forward, &reset, 1);
    for (int e = 0; e < 3; ++e) {
      const EpisodeRecord r = trainer.run_episode();
      EXPECT_EQ(r.reset_steps, 1);
      EXPECT_TRUE(r.reset_succeeded);
    }
    EXPECT_EQ(forward.explored, 3 * 3);  // two steps and the vetoed proposal per episode
    EXPECT_EQ(forward.exploited, 0);
    EXPECT_EQ(reset.explored, explore || warm ? 3 : 0);
    EXPECT_EQ(reset.exploited, explore || warm ? 0 : 3);
  }
}

// The reset critic vetoes stepping away from position 2 on; it values its own
// action (home) at -9 up to position `recoverable_up_to` and -11 beyond. With
// abort_only_if_recoverable, an abort needs the home action to pass the rule.
TEST(Trainer, AnAbortOnlyIfRecoverableNeedsTheResetAgentsOwnActionToPass) {
  struct Case {
    bool only_if_recoverable;
    int recoverable_up_to;
    int64_t forward_steps;
    int64_t own_action_looks;  // act() calls for the reset agent's best action
  };
  // positions 2..9 fail the rule; from position 2 on nothing is recoverable in the third case
  for (const Case k : {Case{false, 1, 2, 0}, Case{true, 2, 2, 1}, Case{true, 1, 10, 8}}) {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset([](float) { return LineEnv::home; },
                        [k](float pos, int64_t a) {
                          if (a == LineEnv::home)
                            return std::vector<float>{pos <= k.recoverable_up_to ? -9.0f : -11.0f};
                          return vetoes_from_position_2(pos);
                        });
    TrainerConfig c = config(Mode::lnt, 10);
    c.abort_only_if_recoverable = k.only_if_recoverable;
    Trainer trainer(c, env, forward, &reset, 1);
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.forward_steps, k.forward_steps) << k.only_if_recoverable << " " << k.recoverable_up_to;
    EXPECT_EQ(r.early_abort, k.forward_steps < 10);
    // the reset agent's own action is looked at only where the forward action fails the rule
    EXPECT_EQ(reset.exploited, k.own_action_looks);
  }
}

// The reset critic vetoes stepping away at position 2 only; the reset agent
// steps away too (to 3), where the forward action passes again. With
// hand_back the forward agent takes over there, with the action that passed.
TEST(Trainer, AHandBackEndsTheResetPhaseOnceTheForwardActionPassesAgain) {
  const auto vetoes_at_2 = [](float pos, int64_t) { return std::vector<float>{pos == 2 ? -11.0f : -9.0f}; };
  for (const bool hand_back : {false, true}) {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    ScriptedAgent reset([](float) { return LineEnv::away; }, vetoes_at_2);
    TrainerConfig c = config(Mode::lnt, 10);
    c.hand_back = hand_back;
    Trainer trainer(c, env, forward, &reset, 1);
    const EpisodeRecord first = trainer.run_episode();
    EXPECT_EQ(first.forward_steps, 2) << hand_back;
    EXPECT_TRUE(first.early_abort);
    if (!hand_back) {  // the reset agent never reaches the start: T steps, then a hard reset
      EXPECT_EQ(first.reset_steps, 10);
      EXPECT_FALSE(first.handed_back);
      EXPECT_TRUE(first.hard_reset);
      EXPECT_EQ(trainer.counters().hand_backs, 0);
      continue;
    }
    EXPECT_EQ(first.reset_steps, 1);  // one reset step is always taken
    EXPECT_TRUE(first.handed_back);
    EXPECT_TRUE(first.reset_succeeded);
    EXPECT_FALSE(first.hard_reset);
    EXPECT_EQ(env.position(), 3);
    EXPECT_EQ(trainer.counters().hand_backs, 1);
    EXPECT_EQ(trainer.counters().reset_successes, 1);
    EXPECT_EQ(forward.explored, 4);     // three forward steps proposed, one at the hand-back
    EXPECT_EQ(reset.q_queries, 4 + 1);  // and the reset phase's first action (the phase record's Q)

    // a checkpoint between the hand-back and the next episode keeps the action that passed
    const nlohmann::json state = trainer.state();
    EXPECT_TRUE(state.at("forward_action_pending").get<bool>());
    LineEnv env2;
    Trainer restored(c, env2, forward, &reset, 99);
    restored.load_state(state);
    EXPECT_EQ(restored.state(), state);

    // the next episode starts with that action, unchecked; after an episode
    // that was not aborted the reset phase goes for the reset set as usual
    const EpisodeRecord second = trainer.run_episode();
    EXPECT_EQ(second.forward_steps, 10);
    EXPECT_FALSE(second.early_abort);
    EXPECT_EQ(forward.explored, 4 + 9);
    EXPECT_EQ(reset.q_queries, 4 + 1 + 9 + 1);
    EXPECT_EQ(second.reset_steps, 10);
    EXPECT_FALSE(second.handed_back);
    EXPECT_TRUE(second.hard_reset);
    EXPECT_EQ(trainer.counters().hand_backs, 1);
  }
}

struct RuleCase {
  AbortRule rule;
  std::vector<float> q;
  bool abort;
};

class EnsembleVote : public ::testing::TestWithParam<RuleCase> {};

// The trainer applies the configured rule to all K values of the proposed action.
TEST_P(EnsembleVote, TrainerAbortsAsTheRuleSays) {
  const RuleCase rc = GetParam();
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, [&](float, int64_t) { return rc.q; },
                      static_cast<int64_t>(rc.q.size()));
  TrainerConfig c = config(Mode::lnt, 4);
  c.abort_rule = rc.rule;
  Trainer trainer(c, env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_EQ(r.early_abort, rc.abort);
  EXPECT_EQ(r.forward_steps, rc.abort ? 0 : 4);
}

INSTANTIATE_TEST_SUITE_P(
    Rules, EnsembleVote,
    ::testing::Values(RuleCase{AbortRule::optimistic, {-30, -10, -10}, false},
                      RuleCase{AbortRule::realistic, {-30, -10, -10}, true},  // mean -16.7 < -10
                      RuleCase{AbortRule::pessimistic, {-30, -10, -10}, true},
                      RuleCase{AbortRule::optimistic, {-30, -11, -12}, true},
                      RuleCase{AbortRule::realistic, {-12, -9, -8}, false},      // mean -9.67
                      RuleCase{AbortRule::pessimistic, {-9, -9.5, -10}, false},  // -10 is at Q_min: safe
                      RuleCase{AbortRule::optimistic, {-10, -10, -10}, false},
                      RuleCase{AbortRule::realistic, {-10, -10, -10}, false},
                      RuleCase{AbortRule::pessimistic, {-10, -10, -10}, false}));

TEST(Trainer, StatusQuoHardResetsAfterEveryEpisodeWithoutResetAgent) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  Trainer trainer(config(Mode::status_quo, 5), env, forward, nullptr, 1);
  for (int e = 0; e < 6; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_TRUE(r.hard_reset);
    EXPECT_FALSE(r.reset_attempted);
    EXPECT_EQ(r.reset_steps, 0);
    EXPECT_EQ(r.forward_return, 1 + 2 + 3 + 4 + 5);  // each episode starts at the start state
  }
  EXPECT_EQ(trainer.counters().hard_resets, 6);
  EXPECT_EQ(trainer.counters().reset_attempts, 0);
}

TEST(Trainer, ForwardOnlyNeverResetsAndNeverConsultsAResetAgent) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::home);
  Trainer trainer(config(Mode::forward_only, 5), env, forward, &reset, 1);
  for (int e = 0; e < 6; ++e) EXPECT_FALSE(trainer.run_episode().hard_reset);
  EXPECT_EQ(env.position(), 30);
  EXPECT_EQ(trainer.counters().hard_resets, 0);
  EXPECT_EQ(reset.q_queries, 0);
  EXPECT_TRUE(reset.observed.empty());
}

TEST(Trainer, TerminalStateForcesAHardResetWithoutResetAttempt) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::terminate), reset = always(LineEnv::home);
  Trainer trainer(config(Mode::lnt, 5, 4), env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.hard_reset);
  EXPECT_FALSE(r.reset_attempted);
  EXPECT_EQ(r.forward_steps, 1);
  ASSERT_EQ(forward.observed.size(), 1u);
  EXPECT_TRUE(forward.observed[0].terminal);
  EXPECT_EQ(trainer.counters().terminations, 1);
  // forward-only has no choice either on a terminal state
  LineEnv env2;
  Trainer forward_only(config(Mode::forward_only, 5), env2, forward, nullptr, 1);
  EXPECT_TRUE(forward_only.run_episode().hard_reset);
}

TEST(Trainer, AStepIntoATerminalStateIsWorthTheTerminalResetValueToTheResetAgent) {
  // the reset agent ends the episode itself: its reward is the reset reward plus what staying there is worth
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::terminate);
  TrainerConfig c = config(Mode::lnt, 1);
  c.terminal_reset_value = -50.0;
  Trainer trainer(c, env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();  // forward: 0->1; reset: terminal at 1
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.hard_reset);
  ASSERT_EQ(reset.observed.size(), 1u);
  EXPECT_DOUBLE_EQ(reset.observed[0].reward, -1.0 - 50.0);
  EXPECT_TRUE(reset.observed[0].terminal);
  // relabelled forward steps get it too; the forward agent keeps its own reward
  LineEnv env2;
  ScriptedAgent forward2 = ScriptedAgent([](float x) { return x < 1.0f ? LineEnv::away : LineEnv::terminate; });
  ScriptedAgent reset2 = always(LineEnv::home);
  c.horizon = 3;
  c.share_experience = true;
  Trainer shared(c, env2, forward2, &reset2, 1);
  shared.run_episode();  // forward: 0->1, then terminal at 1
  ASSERT_EQ(reset2.observed.size(), 2u);
  EXPECT_DOUBLE_EQ(reset2.observed[0].reward, -1.0);
  EXPECT_FALSE(reset2.observed[0].terminal);
  EXPECT_DOUBLE_EQ(reset2.observed[1].reward, -51.0);
  EXPECT_TRUE(reset2.observed[1].terminal);
  ASSERT_EQ(forward2.observed.size(), 2u);
  EXPECT_DOUBLE_EQ(forward2.observed[1].reward, 1.0);
}

TEST(Trainer, IrreversibleVisitsCountEntriesAndTheTrapDefeatsTheResetAgent) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::fall), reset = always(LineEnv::home);
  Trainer trainer(config(Mode::lnt, 4, 2), env, forward, &reset, 1);
  trainer.run_episode();  // falls, stays trapped 4 steps, reset fails
  EXPECT_EQ(trainer.counters().irreversible_visits, 1);
  EXPECT_EQ(trainer.counters().hard_resets, 0);
  trainer.run_episode();  // still trapped; second failure: hard reset
  EXPECT_EQ(trainer.counters().irreversible_visits, 1);
  EXPECT_EQ(trainer.counters().hard_resets, 1);
  trainer.run_episode();  // falls again after the hard reset
  EXPECT_EQ(trainer.counters().irreversible_visits, 2);
}

TEST(Trainer, SharedExperienceRelabelsEachStepForTheOtherAgent) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::home);
  TrainerConfig c = config(Mode::lnt, 2);
  c.share_experience = true;
  Trainer trainer(c, env, forward, &reset, 1);
  trainer.run_episode();  // forward: 0->1->2; reset: 2->0
  ASSERT_EQ(reset.observed.size(), 3u);
  EXPECT_EQ(reset.observed[0].reward, -1.0);  // the reset reward, not the forward reward
  EXPECT_FALSE(reset.observed[0].terminal);
  EXPECT_TRUE(reset.observed[2].terminal);
  ASSERT_EQ(forward.observed.size(), 3u);
  EXPECT_EQ(forward.observed[2].reward, 0.0);  // position after the reset step
  EXPECT_EQ(forward.updates, 3);
  EXPECT_EQ(reset.updates, 3);
}

TEST(Trainer, StateRoundTripsThroughJson) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::away);
  Trainer a(config(Mode::lnt, 3, 2), env, forward, &reset, 7);
  a.run_episode();
  a.run_episode();
  a.run_episode();
  const nlohmann::json state = a.state();
  LineEnv env2;
  Trainer b(config(Mode::lnt, 3, 2), env2, forward, &reset, 99);
  b.load_state(state);
  EXPECT_EQ(b.state(), state);
  EXPECT_EQ(b.counters().hard_resets, 1);
}

}  // namespace
}  // namespace lnt
