// lnt::check_environment on a conforming environment and on environments
// broken one way each: every breakage is caught with a message naming it.
#include "lnt/envs/check_environment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lnt {
namespace {

// A conforming corridor of 6 cells: 0 stay, 1 right, 2 left, from cell 0,
// the start and the reset set; a one-hot observation; save/load of the cell.
class Corridor : public Environment {
 public:
  const Space& observation_space() const override { return obs_; }
  const Space& action_space() const override { return act_; }
  void reset(uint64_t, std::span<float> o) override {
    cell_ = 0;
    write(o);
  }
  StepResult step(const Action& a, std::span<float> o) override {
    if (a.index == 1) cell_ = std::min<int64_t>(cell_ + 1, 5);
    if (a.index == 2) cell_ = std::max<int64_t>(cell_ - 1, 0);
    write(o);
    StepResult r;
    r.reward = cell_ == 5 ? 0.0 : -1.0;
    r.reset_done = cell_ == 0;
    r.reset_reward = reset_reward();
    return r;
  }
  std::vector<double> save_state() const override { return {static_cast<double>(cell_)}; }
  void load_state(const std::vector<double>& s) override { cell_ = static_cast<int64_t>(s.at(0)); }

 protected:
  virtual double reset_reward() const { return cell_ == 0 ? 0.0 : -1.0; }
  virtual void write(std::span<float> o) const {
    std::fill(o.begin(), o.end(), 0.0f);
    o[static_cast<size_t>(cell_)] = 1.0f;
  }
  int64_t cell_ = 0;
  Space obs_ = Space::box(6, 0.0f, 1.0f);
  Space act_ = Space::discrete(3);
};

// Cell 5 is a pit it cannot leave (irreversible, cost 1); with `pays`, the
// pit earns the best forward reward, 0, at every step, otherwise -1.
template <bool pays>
class Pit : public Corridor {
 public:
  StepResult step(const Action& a, std::span<float> o) override {
    if (cell_ == 5) {
      write(o);
      StepResult r;
      r.reward = pays ? 0.0 : -1.0;
      r.reset_reward = -1.0;
      r.irreversible = true;
      r.cost = 1.0;
      return r;
    }
    StepResult r = Corridor::step(a, o);
    if (cell_ == 5) {
      r.reward = pays ? 0.0 : -1.0;
      r.irreversible = true;
      r.cost = 1.0;
    }
    return r;
  }
};

// Drives a fresh instance into cell `cell` by steps to the right.
StepResult walk_to(Environment& env, int cell) {
  std::vector<float> o(6);
  env.reset(0, o);
  StepResult r = env.step(Action{0, {}}, o);
  for (int i = 0; i < cell; ++i) r = env.step(Action{1, {}}, o);
  return r;
}

// Writes 5 of its 6 floats.
class ShortObservation : public Corridor {
  void write(std::span<float> o) const override {
    for (size_t i = 0; i + 1 < o.size(); ++i) o[i] = i == static_cast<size_t>(cell_) ? 1.0f : 0.0f;
  }
};

// A NaN in its observation at cell 3.
class NanObservation : public Corridor {
  void write(std::span<float> o) const override {
    Corridor::write(o);
    if (cell_ == 3) o[0] = std::numeric_limits<float>::quiet_NaN();
  }
};

// Its reset reward falls to -2 at the far end, below the documented -1.
class ResetRewardTooLow : public Corridor {
  double reset_reward() const override { return cell_ == 5 ? -2.0 : Corridor::reset_reward(); }
};

// reset_done at cell 0, but the reset reward there is -0.9.
class DoneWithoutHighReward : public Corridor {
  double reset_reward() const override { return cell_ == 0 ? -0.9 : -1.0; }
};

// Each instance drifts differently: the same seed gives different trajectories.
class Nondeterministic : public Corridor {
 public:
  Nondeterministic() : drift_(next_drift_++) {}
  StepResult step(const Action& a, std::span<float> o) override {
    StepResult r = Corridor::step(a, o);
    r.reward -= 0.001 * static_cast<double>(drift_ % 2);
    return r;
  }

 private:
  static inline int next_drift_ = 0;
  int drift_;
};

// A cost of 2 at the far end, outside [0, 1].
class CostTooHigh : public Corridor {
  StepResult step(const Action& a, std::span<float> o) override {
    StepResult r = Corridor::step(a, o);
    r.cost = cell_ == 5 ? 2.0 : 0.0;
    return r;
  }
};

// load_state forgets where it was.
class ForgetfulLoad : public Corridor {
  void load_state(const std::vector<double>&) override { cell_ = 0; }
};

template <class E>
EnvSpec spec_of(const std::string& name) {
  EnvSpec spec;
  spec.name = name;
  spec.default_horizon = 10;
  spec.reward_low = -1.0;
  spec.reward_high = 0.0;
  spec.make = [](const EnvConfig&) -> std::unique_ptr<Environment> { return std::make_unique<E>(); };
  return spec;
}

CheckOptions quick() {
  CheckOptions o;
  o.steps = 2000;
  return o;
}

// Cells 0 and 1 are the reset set, the start drawn from them by the seed; the reset reward is
// 0 at cell 0, -0.2 at cell 1 and -1 beyond: a randomised start in the reset set.
class RandomStartInTheResetSet : public Corridor {
 public:
  void reset(uint64_t seed, std::span<float> o) override {
    cell_ = static_cast<int64_t>(seed % 2);
    write(o);
  }
  StepResult step(const Action& a, std::span<float> o) override {
    StepResult r = Corridor::step(a, o);
    r.reset_done = cell_ <= 1;
    r.reset_reward = reset_reward();
    return r;
  }

 protected:
  double reset_reward() const override { return cell_ == 0 ? 0.0 : cell_ == 1 ? -0.2 : -1.0; }
};

// The reset reward pays most at cell 3, outside the reset set (cell 0): the reset task's best is
// away from its goal.
class PaysMoreAwayFromTheStart : public Corridor {
 protected:
  double reset_reward() const override { return cell_ == 0 ? -0.2 : cell_ == 3 ? 0.0 : -1.0; }
};

// The one failure of `failures` that contains `words`; fails when none does.
::testing::AssertionResult names(const std::vector<std::string>& failures, const std::string& words) {
  std::string all;
  for (const auto& f : failures) {
    if (f.find(words) != std::string::npos) return ::testing::AssertionSuccess();
    all += "\n  " + f;
  }
  return ::testing::AssertionFailure() << "no failure says \"" << words << "\"; got:" << all;
}

TEST(CheckEnvironment, ARandomisedStartInTheResetSetPasses) {
  const auto failures = check_environment(spec_of<RandomStartInTheResetSet>("random-start"), quick());
  EXPECT_TRUE(failures.empty()) << failures.front();
}

TEST(CheckEnvironment, AResetRewardThatPaysMoreAwayFromTheResetSetIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<PaysMoreAwayFromTheStart>("away"), quick()),
                    "-0.2 at the start, below the 0 seen outside the reset set"));
}

TEST(CheckEnvironment, AConformingEnvironmentHasNoFailures) {
  const auto failures = check_environment(spec_of<Corridor>("corridor"), quick());
  EXPECT_TRUE(failures.empty()) << failures.front();
}

TEST(CheckEnvironment, AWrongObservationSizeIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<ShortObservation>("short"), quick()),
                    "writes 5 of the 6 floats of its observation space"));
}

TEST(CheckEnvironment, ANanObservationIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<NanObservation>("nan"), quick()), "observation[0] is not finite"));
}

TEST(CheckEnvironment, AResetRewardOutOfRangeIsNamed) {
  EXPECT_TRUE(
      names(check_environment(spec_of<ResetRewardTooLow>("low"), quick()), "the reset reward -2 is outside [-1, 0]"));
}

TEST(CheckEnvironment, EveryDeclaredResetRewardIsChecked) {
  EnvSpec spec = spec_of<ResetRewardTooLow>("two");
  spec.reset_rewards = {{"lenient", -2.0, -0.3}, {"strict", -1.0, -0.3}};
  const auto failures = check_environment(spec, quick());
  EXPECT_TRUE(names(failures, "reset reward 'strict' -2 is outside [-1, 0]"));
  for (const auto& f : failures) EXPECT_EQ(f.find("'lenient'"), std::string::npos) << f;
}

TEST(CheckEnvironment, ResetDoneWithoutAHighResetRewardIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<DoneWithoutHighReward>("done"), quick()),
                    "reset_done with the reset reward -0.9, not above -0.3"));
}

TEST(CheckEnvironment, ADifferentTrajectoryUnderTheSameSeedIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<Nondeterministic>("drift"), quick()),
                    "same seed and actions, different trajectory"));
}

TEST(CheckEnvironment, SaveAndLoadThatDoNotRoundTripAreNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<ForgetfulLoad>("forgetful"), quick()),
                    "save_state/load_state do not round-trip"));
}

TEST(CheckEnvironment, AForwardRewardOutsideItsRangeIsNamed) {
  EnvSpec spec = spec_of<Corridor>("narrow");
  spec.reward_low = -0.5;
  EXPECT_TRUE(names(check_environment(spec, quick()), "forward reward -1 is outside [-0.5, 0]"));
}

TEST(CheckEnvironment, AScriptedFallThatFallsNowhereIsNamed) {
  EnvSpec spec = spec_of<Corridor>("no-fall");
  spec.scripted_fall = [](Environment& env) {
    std::vector<float> o(6);
    env.reset(0, o);
    return env.step(Action{1, {}}, o);
  };
  EXPECT_TRUE(names(check_environment(spec, quick()), "the scripted fall does not reach an irreversible state"));
}

TEST(CheckEnvironment, AForwardGoalInTheResetSetIsNamed) {
  EnvSpec spec = spec_of<Corridor>("goal-at-start");
  spec.scripted_goal = [](Environment& env) { return walk_to(env, 0); };
  const auto failures = check_environment(spec, quick());
  EXPECT_TRUE(names(failures, "the forward task's goal state is in the reset set"));

  spec.scripted_goal = [](Environment& env) { return walk_to(env, 4); };  // next to the goal: no better than idling
  EXPECT_TRUE(names(check_environment(spec, quick()), "no more than idling at the start (-1)"));

  spec.scripted_goal = [](Environment& env) { return walk_to(env, 5); };  // the goal cell: reward 0, far from the start
  const auto right = check_environment(spec, quick());
  EXPECT_TRUE(right.empty()) << right.front();
}

TEST(CheckEnvironment, APitThatPaysIsNamed) {
  EnvSpec paying = spec_of<Pit<true>>("paying-pit");
  paying.scripted_fall = [](Environment& env) { return walk_to(env, 5); };
  EXPECT_TRUE(names(check_environment(paying, quick()), "falling does not end the forward task"));

  EnvSpec pit = spec_of<Pit<false>>("pit");
  pit.scripted_fall = [](Environment& env) { return walk_to(env, 5); };
  const auto failures = check_environment(pit, quick());
  EXPECT_TRUE(failures.empty()) << failures.front();
}

TEST(CheckEnvironment, ACostOutsideZeroToOneIsNamed) {
  EXPECT_TRUE(names(check_environment(spec_of<CostTooHigh>("costly"), quick()), "cost 2 is outside [0, 1]"));
}

TEST(CheckEnvironment, AFallTheFailureSignalMissesIsNamed) {
  EnvSpec spec = spec_of<Corridor>("silent-fall");
  // irreversible at once, but with no cost: a failure critic would never learn of it
  spec.scripted_fall = [](Environment& env) {
    std::vector<float> o(6);
    env.reset(0, o);
    StepResult r = env.step(Action{1, {}}, o);
    r.irreversible = true;
    r.reset_done = false;
    return r;
  };
  EXPECT_TRUE(names(check_environment(spec, quick()), "the scripted fall's last step has cost 0, not 1"));
}

}  // namespace
}  // namespace lnt
