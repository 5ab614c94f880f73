// Scripted environment and agents for exact tests of the trainer's rules.
#pragma once

#include <functional>
#include <vector>

#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/core/failure_estimator.hpp"

namespace lnt::testing {

// A walk on a line. Position 0 is the start and the only reset state.
// Actions: 0 = step home (to 0), 1 = step away (+1), 2 = fall into a trap
// (irreversible; every later step stays in the trap), 3 = reach a terminal state.
// Forward reward = position; reset reward = reset_done - 1; cost 1 in the trap.
class LineEnv : public Environment {
 public:
  static constexpr int64_t home = 0, away = 1, fall = 2, terminate = 3;

  const Space& observation_space() const override { return obs_; }
  const Space& action_space() const override { return act_; }
  void reset(uint64_t, std::span<float> o) override {
    position_ = 0;
    trapped_ = false;
    ++resets;
    o[0] = 0.0f;
  }
  StepResult step(const Action& a, std::span<float> o) override {
    ++steps;
    StepResult r;
    if (!trapped_) {
      if (a.index == home) position_ = 0;
      if (a.index == away) position_ += 1;
      if (a.index == fall) trapped_ = true;
      if (a.index == terminate) r.terminated = true;
    }
    o[0] = static_cast<float>(position_);
    r.reward = static_cast<double>(position_);
    r.reset_done = !trapped_ && position_ == 0;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
    r.irreversible = trapped_;
    r.cost = trapped_ ? 1.0 : 0.0;
    return r;
  }
  int64_t position() const { return position_; }

  int64_t resets = 0;  // Calls to reset(), the initial one included.
  int64_t steps = 0;   // Calls to step().

 private:
  Space obs_ = Space::box(1, -1e6f, 1e6f);
  Space act_ = Space::discrete(4);
  int64_t position_ = 0;
  bool trapped_ = false;
};

// An agent whose action and critic values are functions of the observation.
class ScriptedAgent : public Agent, public CriticValues {
 public:
  using PolicyFunction = std::function<int64_t(float position)>;
  using Critic = std::function<std::vector<float>(float position, int64_t action)>;

  ScriptedAgent(PolicyFunction policy, Critic critic = nullptr, int64_t k = 1)
      : policy_(std::move(policy)), critic_(std::move(critic)), k_(k) {}

  void act(std::span<const float> o, bool explore, Action& a) override {
    ++(explore ? explored : exploited);
    a.index = policy_(o[0]);
  }
  bool warming_up() const override { return warm; }
  void observe(const Transition& t) override {
    observed.push_back({t.observation[0], t.action.index, t.reward, t.next_observation[0], t.terminal});
  }
  UpdateStats update() override {
    ++updates;
    return {};
  }
  int64_t ensemble_size() const override { return k_; }
  void q_values(std::span<const float> o, const Action& a, std::span<float> v) override {
    ++q_queries;
    const std::vector<float> q = critic_ ? critic_(o[0], a.index) : std::vector<float>(k_, 0.0f);
    std::copy(q.begin(), q.end(), v.begin());
  }
  void save(const std::string&) const override {}
  void load(const std::string&) override {}

  struct Seen {
    float observation;
    int64_t action;
    double reward;
    float next_observation;
    bool terminal;
  };
  std::vector<Seen> observed;
  int64_t updates = 0;
  int64_t q_queries = 0;
  int64_t explored = 0;   // act() calls asking for an exploring action
  int64_t exploited = 0;  // act() calls asking for the best action
  bool warm = false;      // what warming_up() says

 private:
  PolicyFunction policy_;
  Critic critic_;
  int64_t k_;
};

// An agent that always takes `action` (no critic: its values are 0).
inline ScriptedAgent always(int64_t action) {
  return ScriptedAgent([action](float) { return action; });
}

// A failure estimator whose K values are a function of the observation and
// the action; it records what it is given.
class ScriptedFailure : public FailureEstimator {
 public:
  using Values = std::function<std::vector<float>(float position, int64_t action)>;

  explicit ScriptedFailure(Values values, int64_t k = 1) : values_(std::move(values)), k_(k) {}

  void observe(std::span<const float> o, const Action& a, double cost, std::span<const float> next,
               bool terminal) override {
    observed.push_back({o[0], a.index, cost, next[0], terminal});
  }
  UpdateStats update(Agent&) override {
    ++updates;
    return {};
  }
  int64_t ensemble_size() const override { return k_; }
  void values(std::span<const float> o, const Action& a, std::span<float> out) override {
    ++queries;
    const std::vector<float> v = values_(o[0], a.index);
    std::copy(v.begin(), v.end(), out.begin());
  }

  struct Seen {
    float observation;
    int64_t action;
    double cost;
    float next_observation;
    bool terminal;
  };
  std::vector<Seen> observed;
  int64_t updates = 0;
  int64_t queries = 0;

 private:
  Values values_;
  int64_t k_;
};

}  // namespace lnt::testing
