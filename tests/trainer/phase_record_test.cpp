// The phase records, the honest counters and the paper's protocol, with
// scripted agents on the scripted line: exact outcomes, attempts, Q values,
// discounted reset returns and transitions.
#include "lnt/trainer/phase_record.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "lnt/trainer/trainer.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::always;
using testing::LineEnv;
using testing::ScriptedAgent;

TrainerConfig config(Protocol protocol, int64_t horizon) {
  TrainerConfig c;
  c.mode = Mode::lnt;
  c.protocol = protocol;
  c.horizon = horizon;
  c.q_min = -10.0;
  c.reset_discount = 0.5;
  return c;
}

// A reset agent whose online critics say `online` and whose target critics say `target`.
class TwoCriticAgent : public ScriptedAgent, public TargetCritics {
 public:
  TwoCriticAgent(PolicyFunction policy, Critic online, Critic target)
      : ScriptedAgent(std::move(policy), std::move(online)), target_(std::move(target)) {}
  void target_q_values(std::span<const float> o, const Action& a, std::span<float> v) override {
    ++target_queries;
    const std::vector<float> q = target_(o[0], a.index);
    std::copy(q.begin(), q.end(), v.begin());
  }
  int64_t target_queries = 0;

 private:
  Critic target_;
};

std::vector<float> vetoes_from_2(float position, int64_t) { return {position >= 2 ? -11.0f : -9.0f}; }
std::vector<float> never_vetoes(float, int64_t) { return {-1.0f}; }

TEST(QSpread, MeanLowestAndHighestOfTheEnsemble) {
  const std::vector<float> q{-3.0f, -1.0f, -2.0f};
  const QSpread s = QSpread::of(q);
  EXPECT_DOUBLE_EQ(s.mean, -2.0);
  EXPECT_DOUBLE_EQ(s.min, -3.0);
  EXPECT_DOUBLE_EQ(s.max, -1.0);
  EXPECT_TRUE(std::isnan(QSpread::of({}).mean));
}

// Forward: away, away, vetoed at 2; reset: home in one step, reward 0 there.
TEST(PhaseRecord, AnAbortedForwardPhaseAndTheResetPhaseThatReached) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, vetoes_from_2);
  Trainer trainer(config(Protocol::lnt, 10), env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  const PhaseRecord& f = r.forward_phase;
  EXPECT_TRUE(f.ran);
  EXPECT_EQ(f.start_step, 0);
  EXPECT_EQ(f.steps, 2);
  EXPECT_EQ(f.outcome, PhaseOutcome::aborted);
  EXPECT_DOUBLE_EQ(f.q_first.mean, -9.0);  // the first proposal, at position 0
  EXPECT_DOUBLE_EQ(f.q_veto.mean, -11.0);  // the vetoed one, at position 2
  const PhaseRecord& p = r.reset_phase;
  EXPECT_TRUE(p.ran);
  EXPECT_EQ(p.start_step, 2);
  EXPECT_EQ(p.steps, 1);
  EXPECT_EQ(p.attempt, 1);
  EXPECT_EQ(p.outcome, PhaseOutcome::reached);
  EXPECT_FALSE(p.began_fallen);
  EXPECT_DOUBLE_EQ(p.q_first.mean, -11.0);           // home from position 2: the critic says -11
  EXPECT_DOUBLE_EQ(p.discounted_reset_return, 0.0);  // one step, into the reset set
}

// Away for the whole reset phase: T steps at -1, discounted by 0.5; the second attempt counts 2.
TEST(PhaseRecord, AFailedResetPhaseEarnsTheDiscountedSumAndTheNextAttemptIsTheSecond) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::away);
  TrainerConfig c = config(Protocol::lnt, 3);
  c.reset_attempts = 2;
  Trainer trainer(c, env, forward, &reset, 1);
  const EpisodeRecord first = trainer.run_episode();
  EXPECT_EQ(first.forward_phase.outcome, PhaseOutcome::horizon);
  EXPECT_EQ(first.reset_phase.outcome, PhaseOutcome::failed);
  EXPECT_EQ(first.reset_phase.attempt, 1);
  EXPECT_DOUBLE_EQ(first.reset_phase.discounted_reset_return, -1.0 - 0.5 - 0.25);
  const EpisodeRecord second = trainer.run_episode();
  EXPECT_EQ(second.reset_phase.attempt, 2);
  EXPECT_TRUE(second.hard_reset);
  EXPECT_EQ(trainer.run_episode().reset_phase.attempt, 1);  // after the hard reset, the first again
}

// The forward agent falls into the trap: the reset phase begins fallen and ends fallen.
TEST(PhaseRecord, AResetPhaseAfterAFallBeginsFallenAndEndsFell) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::fall), reset = always(LineEnv::home);
  Trainer trainer(config(Protocol::lnt, 2), env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.forward_phase.fell);
  EXPECT_TRUE(r.reset_phase.began_fallen);
  EXPECT_EQ(r.reset_phase.outcome, PhaseOutcome::fell);
  EXPECT_FALSE(r.reset_phase.fell);  // it was there already: no new entry
}

// lnt.give_up_after: a reset phase in the trap ends after that many steps there, failed, and a hard reset follows.
TEST(PhaseRecord, AResetPhaseGivesUpAfterGiveUpAfterStepsInIrreversibleStates) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::fall), reset = always(LineEnv::home);
  TrainerConfig c = config(Protocol::lnt, 10);
  c.give_up_after = 3;
  Trainer trainer(c, env, forward, &reset, 1);
  const EpisodeRecord r = trainer.run_episode();
  EXPECT_TRUE(r.reset_phase.began_fallen);
  EXPECT_EQ(r.reset_phase.outcome, PhaseOutcome::gave_up);
  EXPECT_EQ(r.reset_phase.steps, 3);  // not the T = 10 of a phase that never gives up
  EXPECT_FALSE(r.reset_succeeded);
  EXPECT_TRUE(r.hard_reset);
  EXPECT_EQ(trainer.counters().reset_steps, 3);
}

// The counters' one declaration: what a file of an older lnt lacks reads as 0, as -1 (not measured, and
// not written back), or as the early aborts; a counter every lnt wrote is required.
TEST(HonestCounting, CountersAnOlderFileLacksReadAsTheirDeclarationSays) {
  nlohmann::json old = TrainerCounters{};
  for (const char* key : {"empty_episodes", "stepped_reset_phases", "stepped_reset_successes", "first_step_vetoes",
                          "hand_backs", "aborts_by_reset_critic"})
    old.erase(key);
  old["early_aborts"] = 7;
  const TrainerCounters c = counters_from_json(old);
  EXPECT_EQ(c.empty_episodes, -1);
  EXPECT_EQ(c.stepped_reset_phases, -1);
  EXPECT_EQ(c.first_step_vetoes, 0);
  EXPECT_EQ(c.hand_backs, 0);
  EXPECT_EQ(c.aborts_by_reset_critic, 7);
  const nlohmann::json back = c;
  EXPECT_FALSE(back.contains("stepped_reset_phases"));  // not measured stays unwritten
  EXPECT_EQ(back.at("first_step_vetoes"), 0);
  nlohmann::json broken = old;
  broken.erase("hard_resets");
  EXPECT_THROW(counters_from_json(broken), nlohmann::json::exception);
}

// lnt's protocol: a veto in the reset set takes no step; such an episode is empty and no stepped reset phase.
TEST(HonestCounting, AVetoInsideTheResetSetIsAnEmptyEpisodeNotAForwardOne) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, [](float, int64_t) { return std::vector<float>{-50.0f}; });
  Trainer trainer(config(Protocol::lnt, 10), env, forward, &reset, 1);
  for (int e = 0; e < 3; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_EQ(r.forward_phase.outcome, PhaseOutcome::aborted);
    EXPECT_EQ(r.reset_phase.outcome, PhaseOutcome::already_there);
    EXPECT_EQ(r.reset_phase.steps, 0);
    EXPECT_TRUE(std::isnan(r.reset_phase.discounted_reset_return));
  }
  const TrainerCounters& c = trainer.counters();
  EXPECT_EQ(c.episodes, 3);
  EXPECT_EQ(c.empty_episodes, 3);
  EXPECT_EQ(c.reset_successes, 3);       // as before: every reset phase that ended in the reset set
  EXPECT_EQ(c.stepped_reset_phases, 0);  // but none took a step
  EXPECT_EQ(c.stepped_reset_successes, 0);
}

TEST(PaperProtocol, EveryResetPhaseTakesAStepAndNothingStalls) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  // the veto at the start: the target critics say -50 there
  TwoCriticAgent reset([](float) { return LineEnv::home; }, never_vetoes,
                       [](float, int64_t) { return std::vector<float>{-50.0f}; });
  TrainerConfig c = config(Protocol::paper, 10);
  c.stall_limit = 2;
  Trainer trainer(c, env, forward, &reset, 1);
  for (int e = 0; e < 5; ++e) {
    const EpisodeRecord r = trainer.run_episode();
    EXPECT_TRUE(r.early_abort);
    EXPECT_EQ(r.forward_steps, 0);
    EXPECT_EQ(r.reset_steps, 1);  // one step home, from home
    EXPECT_EQ(r.reset_phase.outcome, PhaseOutcome::reached);
    EXPECT_FALSE(r.hard_reset);
  }
  EXPECT_FALSE(trainer.stalled());
  EXPECT_EQ(trainer.counters().empty_episodes, 0);
  EXPECT_EQ(trainer.counters().stall_hard_resets, 0);
  EXPECT_EQ(trainer.counters().stepped_reset_phases, 5);
}

TEST(PaperProtocol, TheTargetCriticsVetoNotTheOnlineOnes) {
  for (const Protocol protocol : {Protocol::lnt, Protocol::paper}) {
    LineEnv env;
    ScriptedAgent forward = always(LineEnv::away);
    // online: never below Q_min; target: below it from position 2
    TwoCriticAgent reset([](float) { return LineEnv::home; }, never_vetoes, vetoes_from_2);
    Trainer trainer(config(protocol, 10), env, forward, &reset, 1);
    const EpisodeRecord r = trainer.run_episode();
    if (protocol == Protocol::paper) {
      EXPECT_TRUE(r.early_abort);
      EXPECT_EQ(r.forward_steps, 2);
      EXPECT_EQ(reset.q_queries, 0);
      EXPECT_EQ(reset.target_queries, 3 + 1);  // three proposals, the reset phase's first action
    } else {
      EXPECT_FALSE(r.early_abort);
      EXPECT_EQ(r.forward_steps, 10);
      EXPECT_EQ(reset.target_queries, 0);
    }
  }
}

// The vetoed action is stored as leading to the state after the reset phase, not terminal.
TEST(PaperProtocol, TheForwardAgentStoresTheTeleportTransition) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  TwoCriticAgent reset([](float) { return LineEnv::home; }, never_vetoes, vetoes_from_2);
  Trainer trainer(config(Protocol::paper, 10), env, forward, &reset, 1);
  trainer.run_episode();
  ASSERT_EQ(forward.observed.size(), 3u);  // two executed steps, then the teleport
  const auto& teleport = forward.observed.back();
  EXPECT_FLOAT_EQ(teleport.observation, 2.0f);       // where the action was vetoed
  EXPECT_EQ(teleport.action, LineEnv::away);         // the vetoed action
  EXPECT_FLOAT_EQ(teleport.next_observation, 0.0f);  // the state after the reset phase
  EXPECT_DOUBLE_EQ(teleport.reward, 0.0);            // the forward reward of the reset's last step (position 0)
  EXPECT_FALSE(teleport.terminal);
}

TEST(PaperProtocol, LntsProtocolStoresNoTransitionForTheVetoedAction) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away);
  ScriptedAgent reset([](float) { return LineEnv::home; }, vetoes_from_2);
  Trainer trainer(config(Protocol::lnt, 10), env, forward, &reset, 1);
  trainer.run_episode();
  EXPECT_EQ(forward.observed.size(), 2u);
}

TEST(PaperProtocol, NeedsAResetAgentWithTargetCritics) {
  LineEnv env;
  ScriptedAgent forward = always(LineEnv::away), reset = always(LineEnv::home);
  EXPECT_THROW(Trainer(config(Protocol::paper, 10), env, forward, &reset, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lnt
