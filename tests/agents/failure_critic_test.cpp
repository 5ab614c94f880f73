// The failure critic: its target on hand-made transitions, the share of
// failures in its minibatches, what it learns on a three-cell ledge, and a
// checkpoint that resumes it exactly; with an agent, the agent's best actions;
// its heads' passes shared out in ranges give the numbers of one thread.
#include "lnt/agents/failure_critic.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "lnt/trainer/update_worker.hpp"
#include "support/scripted.hpp"
#include "support/work_shares.hpp"

namespace lnt {
namespace {

TEST(FailureCritic, TheTargetIsTheCostThenTheWorstHeadDiscounted) {
  // a failure (terminal), a safe step, a safe terminal step, half a failure
  const torch::Tensor costs = torch::tensor({1.0f, 0.0f, 0.0f, 0.5f});
  const torch::Tensor terminals = torch::tensor({1.0f, 0.0f, 1.0f, 0.0f});
  const torch::Tensor next = torch::tensor({{0.2f, 0.4f, 0.9f, 0.1f}, {0.3f, 0.1f, 0.5f, 0.6f}});  // [K = 2, B = 4]
  const torch::Tensor y = FailureCritic::target(costs, terminals, next, 0.9);
  const std::vector<float> expected = {1.0f, 0.9f * 0.4f, 0.0f, 0.5f + 0.5f * 0.9f * 0.6f};
  for (int64_t i = 0; i < 4; ++i) EXPECT_NEAR(y[i].item<float>(), expected[i], 1e-6) << i;
}

// Three cells in a row and a drop past the last: action 1 moves right, 0 stays.
struct Ledge {
  static std::vector<float> cell(int64_t c) {
    std::vector<float> o(3, 0.0f);
    o[static_cast<size_t>(c)] = 1.0f;
    return o;
  }
};

FailureCriticConfig ledge_config() {
  FailureCriticConfig c;
  c.gamma = 0.5;
  c.ensemble_size = 2;
  c.hidden = {32, 32};
  c.learning_rate = 3e-3;
  c.tau = 0.05;
  c.batch_size = 64;
  c.learning_starts = 1;
  return c;
}

// Every (cell, action) of the ledge, `copies` times; the drop is a terminal failure.
void observe_ledge(FailureCritic& critic, int copies) {
  for (int n = 0; n < copies; ++n)
    for (int64_t c = 0; c < 3; ++c)
      for (int64_t a = 0; a < 2; ++a) {
        const bool falls = c == 2 && a == 1;
        const int64_t next = falls ? c : c + a;
        critic.observe(Ledge::cell(c), Action{a, {}}, falls ? 1.0 : 0.0, Ledge::cell(next), falls);
      }
}

// The forward policy always moves right.
torch::Tensor always_right(const torch::Tensor& observations) { return torch::ones({observations.size(0), 1}); }

TEST(FailureCritic, FailuresMakeUpTheirShareOfEachMinibatch) {
  FailureCriticConfig config = ledge_config();
  config.batch_size = 100;
  config.failure_fraction = 0.3;
  FailureCritic critic(config, Space::box(3, 0.0f, 1.0f), Space::discrete(2), 7);
  for (int n = 0; n < 500; ++n) critic.observe(Ledge::cell(0), Action{0, {}}, 0.0, Ledge::cell(0), false);
  EXPECT_EQ(critic.sample().rewards.sum().item<float>(), 0.0f);  // no failure yet: all from the rest
  critic.observe(Ledge::cell(2), Action{1, {}}, 1.0, Ledge::cell(2), true);
  EXPECT_EQ(critic.failures_stored(), 1);
  const ReplayBatch batch = critic.sample();
  EXPECT_EQ(batch.rewards.size(1), 100);
  EXPECT_GE(batch.rewards.sum().item<float>(), 30.0f);  // 30 drawn from the one failure, any more by chance
  EXPECT_LE(batch.rewards.sum().item<float>(), 35.0f);
}

TEST(FailureCritic, OnALedgeItLearnsTheDiscountedChanceOfTheDrop) {
  FailureCritic critic(ledge_config(), Space::box(3, 0.0f, 1.0f), Space::discrete(2), 3);
  observe_ledge(critic, 50);
  for (int i = 0; i < 3000; ++i) ASSERT_TRUE(critic.update(always_right).updated);
  std::vector<float> q(2);
  const auto value = [&](int64_t c, int64_t a) {
    critic.values(Ledge::cell(c), Action{a, {}}, q);
    return 0.5f * (q[0] + q[1]);
  };
  // under "always right": the drop now, in one step, in two
  EXPECT_NEAR(value(2, 1), 1.0f, 0.05f);
  EXPECT_NEAR(value(2, 0), 0.5f, 0.05f);
  EXPECT_NEAR(value(1, 1), 0.5f, 0.05f);
  EXPECT_NEAR(value(1, 0), 0.25f, 0.05f);
  EXPECT_NEAR(value(0, 1), 0.25f, 0.05f);
  for (float v : q) {
    EXPECT_GE(v, 0.0f);
    EXPECT_LE(v, 1.0f);
  }
}

TEST(FailureCritic, ACheckpointResumesItExactly) {
  const Space observations = Space::box(3, 0.0f, 1.0f), actions = Space::box(1, -2.0f, 2.0f);
  const auto right = [](const torch::Tensor& o) { return torch::full({o.size(0), 1}, 2.0f); };
  FailureCritic a(ledge_config(), observations, actions, 5), b(ledge_config(), observations, actions, 99);
  for (int n = 0; n < 200; ++n)
    a.observe(Ledge::cell(n % 3), Action{0, {n % 2 ? 2.0f : -2.0f}}, n % 3 == 2 ? 1.0 : 0.0, Ledge::cell(0), false);
  for (int i = 0; i < 20; ++i) a.update(right);
  torch::serialize::OutputArchive out;
  a.save(out);
  std::ostringstream bytes;
  out.save_to(bytes);
  torch::serialize::InputArchive in;
  std::istringstream read(bytes.str());
  in.load_from(read);
  b.load(in);
  EXPECT_EQ(b.updates(), 20);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(a.update(right).loss, b.update(right).loss) << i;
  std::vector<float> qa(2), qb(2);
  a.values(Ledge::cell(1), Action{0, {1.0f}}, qa);
  b.values(Ledge::cell(1), Action{0, {1.0f}}, qb);
  EXPECT_EQ(qa, qb);
}

// An agent without a batched policy is asked one next state at a time: the
// same steps as with the policy given as a function.
TEST(FailureCritic, WithAnAgentTheTargetTakesTheAgentsBestActions) {
  FailureCritic by_function(ledge_config(), Space::box(3, 0.0f, 1.0f), Space::discrete(2), 3);
  FailureCritic by_agent(ledge_config(), Space::box(3, 0.0f, 1.0f), Space::discrete(2), 3);
  observe_ledge(by_function, 5);
  observe_ledge(by_agent, 5);
  testing::ScriptedAgent right([](float) { return int64_t{1}; });
  for (int i = 0; i < 10; ++i)
    EXPECT_DOUBLE_EQ(by_function.update(always_right).loss, by_agent.update(right).loss) << i;
  EXPECT_EQ(right.exploited, 10 * ledge_config().batch_size);  // act() without exploration, once per next state
  EXPECT_EQ(right.explored, 0);
}

// Head by head on this thread, the odd heads on another thread at once, or
// helped by the update worker: bit for bit the losses and values of one thread.
TEST(FailureCritic, SharedHeadWorkGivesTheNumbersOfOneThread) {
  torch::set_num_threads(1);
  FailureCriticConfig config = ledge_config();
  config.ensemble_size = 5;
  const Space observations = Space::box(3, 0.0f, 1.0f), actions = Space::discrete(2);
  FailureCritic whole(config, observations, actions, 3), cut(config, observations, actions, 3),
      concurrent(config, observations, actions, 3), helped(config, observations, actions, 3);
  testing::MemberByMember member_by_member;
  testing::OddMembersElsewhere odd_members_elsewhere;
  UpdateWorker worker;
  testing::ScriptedAgent idle([](float) { return int64_t{0}; });  // its update returns at once: the worker helps
  cut.share_work(&member_by_member);
  concurrent.share_work(&odd_members_elsewhere);
  helped.share_work(&worker);
  for (FailureCritic* critic : {&whole, &cut, &concurrent, &helped}) observe_ledge(*critic, 5);
  for (int i = 0; i < 30; ++i) {
    const double expected = whole.update(always_right).loss;
    ASSERT_EQ(cut.update(always_right).loss, expected) << i;
    ASSERT_EQ(concurrent.update(always_right).loss, expected) << i;
    worker.start(idle);
    while (!worker.helping(1)) std::this_thread::yield();  // the worker helps from the first piece on
    const double helped_loss = helped.update(always_right).loss;
    worker.wait();
    ASSERT_EQ(helped_loss, expected) << i;
  }
  std::vector<float> q_whole(5), q(5);
  whole.values(Ledge::cell(1), Action{1, {}}, q_whole);
  for (FailureCritic* critic : {&cut, &concurrent, &helped}) {
    critic->values(Ledge::cell(1), Action{1, {}}, q);
    EXPECT_EQ(q, q_whole);
  }
  helped.share_work(nullptr);
}

}  // namespace
}  // namespace lnt
