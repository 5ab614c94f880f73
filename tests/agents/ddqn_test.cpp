// Double DQN: exploration schedule, ensemble values, learning known Q values,
// NaN detection, and save-load-continue equal to never stopping.
#include "lnt/agents/ddqn.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

const Space kUnitSquare = Space::box(2, 0.0f, 1.0f);
const Space kTwoActions = Space::discrete(2);

DdqnConfig small(int64_t k = 1) {
  DdqnConfig c;
  c.hidden = {16};
  c.learning_rate = 1e-2;
  c.replay.batch_size = 16;
  c.replay.buffer_size = 1000;
  c.replay.learning_starts = 16;
  c.target_update_period = 20;
  c.replay.ensemble_size = k;
  c.replay.gamma = 0.5;
  return c;
}

TEST(Ddqn, EpsilonDecaysLinearly) {
  DdqnConfig c = small();
  c.epsilon_start = 0.5;
  c.epsilon_end = 0.1;
  c.epsilon_decay_steps = 4;
  DdqnAgent agent(c, kUnitSquare, kTwoActions, 1, "forward");
  std::vector<float> o{1, 0};
  Action a;
  std::vector<double> eps;
  for (int i = 0; i < 6; ++i) {
    eps.push_back(agent.epsilon());
    agent.act(o, true, a);
  }
  EXPECT_NEAR(eps[0], 0.5, 1e-12);
  EXPECT_NEAR(eps[2], 0.3, 1e-12);
  EXPECT_NEAR(eps[4], 0.1, 1e-12);
  EXPECT_NEAR(eps[5], 0.1, 1e-12);
  agent.act(o, false, a);  // greedy actions do not advance the schedule
  EXPECT_NEAR(agent.epsilon(), 0.1, 1e-12);
}

// Online and target network on s', online forward and backward on s: five
// passes of 2 x (2*16 + 16*2) = 128 FLOPs per sample, for each of K members' 16.
TEST(Ddqn, UpdateFlopsAreFivePassesOfEveryMember) {
  EXPECT_DOUBLE_EQ(DdqnAgent(small(3), kUnitSquare, kTwoActions, 1, "forward").update_flops(), 5.0 * 3 * 16 * 128);
}

TEST(Ddqn, QValuesReportAllKMembers) {
  DdqnAgent agent(small(4), kUnitSquare, kTwoActions, 3, "reset");
  std::vector<float> o{0, 1}, q(4);
  agent.q_values(o, Action{1, {}}, q);
  const torch::Tensor all = agent.all_q_values(o);
  ASSERT_EQ(all.sizes(), (std::vector<int64_t>{4, 2}));
  for (int k = 0; k < 4; ++k) EXPECT_FLOAT_EQ(q[k], all[k][1].item<float>());
  EXPECT_NE(q[0], q[1]);  // members start apart
}

// Two states: in state A, action 0 ends the episode with reward -1 (a terminal
// back to A: without terminal masking it would be worth -2) and action 1 costs
// -1.5 and stays in A; with gamma 0.5, Q(A,0) = -1 and Q(A,1) = -1.5 + 0.5 * -1 = -2.
// State B loops forever at -1: Q(B, .) = -1 / (1 - 0.5) = -2.
TEST(Ddqn, LearnsKnownValuesWithTerminalsAndBootstrapping) {
  DdqnAgent agent(small(2), kUnitSquare, kTwoActions, 5, "forward");
  std::vector<float> a{1, 0}, b{0, 1};
  std::mt19937_64 rng(0);
  for (int i = 0; i < 3000; ++i) {
    const int64_t act = static_cast<int64_t>(rng() % 2);
    if (i % 2 == 0)
      agent.observe({a, Action{act, {}}, act == 0 ? -1.0 : -1.5, a, act == 0});
    else
      agent.observe({b, Action{act, {}}, -1.0, b, false});
    agent.update();
  }
  const torch::Tensor qa = agent.all_q_values(a), qb = agent.all_q_values(b);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(qa[k][0].item<float>(), -1.0f, 0.1f);
    EXPECT_NEAR(qa[k][1].item<float>(), -2.0f, 0.1f);
    EXPECT_NEAR(qb[k][0].item<float>(), -2.0f, 0.15f);
    EXPECT_NEAR(qb[k][1].item<float>(), -2.0f, 0.15f);
  }
  Action greedy;
  agent.act(a, false, greedy);
  EXPECT_EQ(greedy.index, 0);
}

TEST(Ddqn, NonFiniteLossIsReportedWithTheAgentName) {
  DdqnAgent agent(small(), kUnitSquare, kTwoActions, 1, "reset");
  std::vector<float> o{1, 0};
  for (int i = 0; i < 16; ++i) agent.observe({o, Action{0, {}}, std::nan(""), o, false});
  try {
    agent.update();
    FAIL() << "expected a NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("reset agent"), std::string::npos);
  }
}

TEST(Ddqn, RejectsAReplayBufferLargerThanTheMachine) {
  DdqnConfig c = small();
  c.replay.buffer_size = int64_t{1} << 40;
  try {
    DdqnAgent agent(c, kUnitSquare, kTwoActions, 1, "reset");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("reset.buffer_size = 1099511627776 needs"), std::string::npos) << e.what();
  }
}

TEST(Ddqn, RejectsBoxActions) {
  EXPECT_THROW(DdqnAgent(small(), kUnitSquare, Space::box(2, -1, 1), 1, "forward"), ConfigError);
}

void feed(DdqnAgent& agent, std::mt19937_64& rng, int n) {
  std::vector<float> o(2), next(2);
  Action act;
  for (int i = 0; i < n; ++i) {
    o = {static_cast<float>(rng() % 2), 1.0f};
    next = {1.0f - o[0], 1.0f};
    agent.act(o, true, act);
    agent.observe({o, act, o[0] > 0 ? 0.0 : -1.0, next, i % 7 == 0});
    agent.update();
  }
}

// Save mid-run, load into a fresh agent, continue: the same numbers as never stopping.
TEST(Ddqn, SaveLoadContinueIsBitIdentical) {
  torch::set_num_threads(1);
  const auto path = (std::filesystem::temp_directory_path() / "lnt_ddqn_test.pt").string();
  DdqnAgent straight(small(3), kUnitSquare, kTwoActions, 11, "forward");
  std::mt19937_64 data_a(4);
  feed(straight, data_a, 100);
  straight.save(path);
  feed(straight, data_a, 100);

  DdqnAgent resumed(small(3), kUnitSquare, kTwoActions, 999, "forward");  // other seed: everything comes from the file
  resumed.load(path);
  std::mt19937_64 skip(4);
  {
    DdqnAgent scratch(small(3), kUnitSquare, kTwoActions, 11, "forward");
    feed(scratch, skip, 100);  // advance the data stream exactly as before the save
  }
  feed(resumed, skip, 100);
  std::filesystem::remove(path);

  for (std::vector<float> o : {std::vector<float>{0, 1}, std::vector<float>{1, 1}})
    EXPECT_TRUE(torch::equal(straight.all_q_values(o), resumed.all_q_values(o)));
  EXPECT_EQ(straight.updates(), resumed.updates());
  EXPECT_DOUBLE_EQ(straight.epsilon(), resumed.epsilon());
}

TEST(Ddqn, ActBatchIsTheGreedyActionRowByRow) {
  DdqnAgent agent(small(3), kUnitSquare, kTwoActions, 4, "forward");
  std::vector<float> observations;
  for (int i = 0; i < 20; ++i) {
    observations.push_back(static_cast<float>(i % 5) / 4.0f);
    observations.push_back(static_cast<float>(i / 5) / 3.0f);
  }
  std::vector<float> batched(20);
  ASSERT_TRUE(agent.act_batch(observations, batched));
  Action one = Action::for_space(kTwoActions);
  for (size_t i = 0; i < 20; ++i) {
    agent.act(std::span<const float>(observations).subspan(2 * i, 2), /*explore=*/false, one);
    EXPECT_EQ(batched[i], static_cast<float>(one.index)) << i;
  }
}

}  // namespace
}  // namespace lnt
