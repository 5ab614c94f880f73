// The real-time loop's parts: the control clock's counts and histogram, the acting copies of the
// actor-critics, and the learner thread behind the stand-ins the trainer holds.
#include <gtest/gtest.h>

#include <thread>

#include "lnt/core/agent_facets.hpp"
#include "lnt/core/error.hpp"
#include "lnt/trainer/control_clock.hpp"
#include "lnt/trainer/real_time_learner.hpp"
#include "support/actor_critics.hpp"

namespace lnt {
namespace {

using namespace std::chrono_literals;

TEST(MillisecondHistogram, QuantilesAreTheUpperEdgesOfTheirBins) {
  MillisecondHistogram h;
  EXPECT_EQ(h.quantile(0.99), 0.0);
  for (int i = 0; i < 98; ++i) h.add(0.123);  // bin [0.12, 0.13)
  h.add(3.5);                                 // bin [3.50, 3.51)
  h.add(42.0);                                // bin [42, 43)
  EXPECT_EQ(h.count(), 100);
  EXPECT_DOUBLE_EQ(h.quantile(0.5), 0.13);
  EXPECT_DOUBLE_EQ(h.quantile(0.98), 0.13);
  EXPECT_NEAR(h.quantile(0.99), 3.51, 1e-12);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 42.0);  // never above the largest time
  EXPECT_DOUBLE_EQ(h.max(), 42.0);
  h.add(5000.0);  // beyond a second: the last bin
  EXPECT_EQ(h.bins().back(), 1);
  MillisecondHistogram back;
  back.load_state(h.state());
  EXPECT_EQ(back.bins(), h.bins());
  EXPECT_EQ(back.count(), 101);
  EXPECT_DOUBLE_EQ(back.max(), 5000.0);
}

TEST(ControlClock, LateActionsAreMissedTicksAndAHoldStartsANewTick) {
  ControlClock clock(100.0);  // 10 ms ticks
  EXPECT_THROW(ControlClock(0.0), std::invalid_argument);
  // the first step starts the clock: no latency, nothing to miss
  clock.before_step();
  clock.after_step();
  EXPECT_EQ(clock.ticks(), 1);
  EXPECT_EQ(clock.latency().count(), 0);
  // an action 40 ms after its observation is late for its tick
  std::this_thread::sleep_for(40ms);
  clock.before_step();
  clock.after_step();
  EXPECT_EQ(clock.ticks(), 2);
  EXPECT_EQ(clock.latency().count(), 1);
  EXPECT_GE(clock.latency().max(), 40.0);
  EXPECT_EQ(clock.missed_ticks(), 1);
  EXPECT_GE(clock.late_ticks(), 1);
  // held still (a hard reset, an evaluation): the wait is neither latency nor a miss
  const int64_t missed = clock.missed_ticks();
  clock.hold();
  clock.hold();  // a second hold before a step is the same hold
  std::this_thread::sleep_for(40ms);
  clock.before_step();
  clock.after_step();
  EXPECT_EQ(clock.holds(), 1);
  EXPECT_GE(clock.held_seconds(), 0.04);
  EXPECT_EQ(clock.latency().count(), 1);
  EXPECT_EQ(clock.missed_ticks(), missed);
  // an action ready at once waits for its tick: the period is at least 10 ms
  clock.before_step();
  clock.after_step();
  EXPECT_EQ(clock.period().count(), 2);
  EXPECT_GE(clock.period().max(), 10.0);
  // its state goes through a checkpoint
  ControlClock resumed(100.0);
  resumed.load_state(clock.state());
  EXPECT_EQ(resumed.ticks(), 4);
  EXPECT_EQ(resumed.missed_ticks(), clock.missed_ticks());
  EXPECT_EQ(resumed.holds(), 1);
  EXPECT_EQ(resumed.latency().count(), 2);
  EXPECT_EQ(resumed.summary()["latency_ms"]["count"], 2);
  EXPECT_NE(clock.histogram_csv().find("upper_ms,latency,period\n"), std::string::npos);
}

const Space kObs = Space::box(3, -10.0f, 10.0f);
const Space kAct = Space::box({-2.0f, 0.0f}, {2.0f, 1.0f});

AgentConfig small(const std::string& algo, int64_t k) { return testing::small_actor_critic(algo, k); }

// A transition of a fixed random walk.
struct Walk {
  std::mt19937 rng{7};
  std::vector<float> s = {0.0f, 0.0f, 0.0f}, next = s;
  Action a = Action::for_space(kAct);
  void step(Agent& agent) {
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float& x : next) x = u(rng);
    a.values = {2.0f * u(rng), 0.5f + 0.5f * u(rng)};
    agent.observe({s, a, u(rng), next, false});
    s = next;
  }
};

void expect_same_actions_and_values(Agent& a, Agent& b) {
  Action x = Action::for_space(kAct), y = Action::for_space(kAct);
  const int64_t k = facet<CriticValues>(a)->ensemble_size();
  std::vector<float> qa(static_cast<size_t>(k)), qb(qa.size()), ta(qa.size()), tb(qa.size());
  for (const std::vector<float>& s : {std::vector<float>{0.1f, -0.2f, 0.3f}, std::vector<float>{2.0f, 1.0f, -3.0f}}) {
    a.act(s, /*explore=*/false, x);
    b.act(s, /*explore=*/false, y);
    EXPECT_EQ(x.values, y.values);
    facet<CriticValues>(a)->q_values(s, x, qa);
    facet<CriticValues>(b)->q_values(s, x, qb);
    EXPECT_EQ(qa, qb);
    facet<TargetCritics>(a)->target_q_values(s, x, ta);
    facet<TargetCritics>(b)->target_q_values(s, x, tb);
    EXPECT_EQ(ta, tb);
  }
}

TEST(ActingCopies, APublishedCopyActsAndJudgesAsItsAgentAndWarmsUpWithIt) {
  for (const std::string algo : {"sac", "td3", "ddpg"}) {
    SCOPED_TRACE(algo);
    std::unique_ptr<Agent> agent = make_agent(small(algo, algo == "ddpg" ? 1 : 3), kObs, kAct, 1, "reset");
    auto* copies = facet<ActingCopies>(*agent);
    ASSERT_NE(copies, nullptr);
    std::unique_ptr<Agent> copy = copies->acting_copy(99);
    EXPECT_TRUE(copy->warming_up());
    expect_same_actions_and_values(*agent, *copy);
    Walk walk;
    for (int i = 0; i < 40; ++i) {
      walk.step(*agent);
      agent->update();
    }
    EXPECT_FALSE(agent->warming_up());
    EXPECT_TRUE(copy->warming_up());  // until published
    Action before = Action::for_space(kAct), after = Action::for_space(kAct);
    copy->act(walk.s, false, before);
    copies->publish(*copy);
    EXPECT_FALSE(copy->warming_up());
    copy->act(walk.s, false, after);
    EXPECT_NE(before.values, after.values);  // it learnt, and the copy has it
    expect_same_actions_and_values(*agent, *copy);
    EXPECT_THROW(copies->publish(*agent), std::invalid_argument);  // only into a copy
  }
}

TEST(RealTimeLearner, TheLearnerThreadUpdatesTheAgentsAndTheStandInsActWithTheirWeights) {
  std::unique_ptr<Agent> forward = make_agent(small("sac", 1), kObs, kAct, 1, "forward");
  std::unique_ptr<Agent> reset = make_agent(small("sac", 3), kObs, kAct, 2, "reset");
  RealTimeLearner learner(*forward, reset.get(), 3, kAct, 5);
  Agent& f = learner.forward();
  Agent* r = learner.reset();
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(facet<CriticValues>(*r)->ensemble_size(), 3);
  Walk walk;
  for (int i = 0; i < 60; ++i) {  // both agents learn from each step, as with shared experience
    walk.step(f);
    walk.step(*r);
    f.update();
    r->update();
  }
  // the learner runs the updates due as fast as it can; wait for some of both agents'
  const auto deadline = Clock::now() + 60s;
  auto updates = [&](const char* who) { return learner.summary(120)["agents"][who]["updates"].get<int64_t>(); };
  while ((updates("forward") < 5 || updates("reset") < 5) && Clock::now() < deadline) std::this_thread::sleep_for(5ms);
  ASSERT_GE(updates("forward"), 5);
  ASSERT_GE(updates("reset"), 5);
  {
    const RealTimeLearner::Hold hold(learner);  // parked: the agents hold every step sent, 60 each
    EXPECT_FALSE(forward->warming_up());
    EXPECT_FALSE(f.warming_up());
    expect_same_actions_and_values(*forward, f);
    expect_same_actions_and_values(*reset, *r);
    const nlohmann::json state = learner.state();
    EXPECT_EQ(state.size(), 2u);
  }
  // the stand-in's update() reports the learner's updates since its last call
  bool reported = false;
  for (int i = 0; i < 2000 && !reported; ++i) {
    walk.step(f);
    reported = f.update().updated;
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(reported);
  EXPECT_THROW(f.save("/nonexistent"), std::logic_error);
}

TEST(RealTimeLearner, AnAgentWithoutActingCopiesIsAConfigError) {
  std::unique_ptr<Agent> ddqn = make_agent(AgentConfig::of("ddqn", AgentRole::forward), Space::box(2, -1.0f, 1.0f),
                                           Space::discrete(3), 1, "forward");
  try {
    RealTimeLearner learner(*ddqn, nullptr, 2, Space::discrete(3), 5);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("forward agent"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lnt
