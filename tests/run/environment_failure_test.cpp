// An environment that fails: a value that is not finite stops the run at the
// step where it appears (or is counted, as set), an exception from step() ends
// the run with its summary, and either names the environment, the env step and
// the phase, and says how the run resumes. A resume that asks for fewer steps
// than were taken is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/step_guard.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/run.hpp"
#include "support/files.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::LineEnv;
using testing::read_file;
using testing::temp_dir;

// The scripted line whose `bad_step`-th step (counted over the instance's life) goes wrong.
class FailingLine : public LineEnv {
 public:
  enum class How { nan_observation, infinite_reward, nan_reset_reward, throws };
  FailingLine(How how, int64_t bad_step) : how_(how), bad_step_(bad_step) {}
  StepResult step(const Action& a, std::span<float> o) override {
    StepResult r = LineEnv::step(a, o);
    if (steps != bad_step_) return r;
    switch (how_) {
      case How::nan_observation:
        o[0] = std::numeric_limits<float>::quiet_NaN();
        break;
      case How::infinite_reward:
        r.reward = std::numeric_limits<double>::infinity();
        break;
      case How::nan_reset_reward:
        r.reset_reward = std::numeric_limits<double>::quiet_NaN();
        break;
      case How::throws:
        throw std::runtime_error("motor driver fault");
    }
    return r;
  }
  std::vector<double> save_state() const override { return {static_cast<double>(position())}; }

 private:
  How how_;
  int64_t bad_step_;
};

void register_failing(const std::string& name, FailingLine::How how, int64_t bad_step) {
  if (EnvRegistry::global().find(name)) return;
  EnvSpec spec;
  spec.name = name;
  spec.description = "the scripted line, failing at one step";
  spec.default_horizon = 20;
  spec.make = [how, bad_step](const EnvConfig&) -> std::unique_ptr<Environment> {
    return std::make_unique<FailingLine>(how, bad_step);
  };
  EnvRegistry::global().add(spec);
}

RunResult train_on(const std::string& env, const fs::path& dir, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.end(),
                   {"env.name=" + env, "run.output_dir=" + dir.string(), "run.name=run", "run.total_steps=600",
                    "run.eval_every_steps=0", "run.check_env=false", "lnt.parallel_updates=false",
                    "forward.learning_starts=50", "reset.learning_starts=50"});
  RunOptions options;
  options.progress = false;
  options.plots = false;
  std::ostringstream log;
  options.log = &log;
  return train_run(load_config(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml", overrides), options);
}

nlohmann::json summary_of(const fs::path& run) { return nlohmann::json::parse(read_file(run / "summary.json")); }

TEST(StepGuard, NamesTheFirstValueThatIsNotFinite) {
  StepResult r;
  std::vector<float> o{0.0f, std::numeric_limits<float>::quiet_NaN()};
  ASSERT_TRUE(non_finite_value(r, o));
  EXPECT_EQ(non_finite_value(r, o)->describe(), "observation[1] is nan");
  o[1] = 1.0f;
  EXPECT_FALSE(non_finite_value(r, o));
  r.reset_reward = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(non_finite_value(r, o)->describe(), "reset_reward is -inf");
  r.reward = std::numeric_limits<double>::quiet_NaN();
  EXPECT_STREQ(non_finite_value(r, o)->field, "reward");  // the first in order: observation, reward, reset reward
  EXPECT_STREQ(non_finite_value(r, o)->failure(), "the environment returned a non-finite reward");
}

TEST(EnvironmentFailure, ANanObservationStopsTheRunAtItsStepNamingTheField) {
  register_failing("test-nan-observation", FailingLine::How::nan_observation, 352);
  const fs::path dir = temp_dir("env_failure_nan");
  const RunResult result = train_on("test-nan-observation", dir);
  EXPECT_FALSE(result.ok);
  ASSERT_TRUE(result.environment_failure);
  EXPECT_THROW(std::rethrow_exception(result.environment_failure), EnvironmentError);  // as thrown, not sliced
  const nlohmann::json s = summary_of(dir / "run");
  EXPECT_EQ(s["status"], "failed");
  const std::string message = s["message"];
  EXPECT_NE(message.find("environment 'test-nan-observation'"), std::string::npos) << message;
  EXPECT_NE(message.find("env step 352 ("), std::string::npos) << message;
  EXPECT_NE(message.find("observation[0] is nan"), std::string::npos) << message;
  EXPECT_EQ(message.find("learning rate"), std::string::npos) << message;
  EXPECT_NE(message.find("no checkpoint was written yet"), std::string::npos) << message;
  EXPECT_EQ(s["counters"]["env_steps"], 351);  // nothing of the bad step was counted, stored or learnt from
}

TEST(EnvironmentFailure, NonFiniteRewardsAreNamedToo) {
  register_failing("test-inf-reward", FailingLine::How::infinite_reward, 40);
  register_failing("test-nan-reset-reward", FailingLine::How::nan_reset_reward, 41);
  const fs::path dir = temp_dir("env_failure_rewards");
  train_on("test-inf-reward", dir / "a");
  EXPECT_NE(summary_of(dir / "a" / "run")["message"].get<std::string>().find("env step 40 ("), std::string::npos);
  EXPECT_NE(summary_of(dir / "a" / "run")["message"].get<std::string>().find("reward is inf"), std::string::npos);
  train_on("test-nan-reset-reward", dir / "b");
  EXPECT_NE(summary_of(dir / "b" / "run")["message"].get<std::string>().find("reset_reward is nan"), std::string::npos);
}

TEST(EnvironmentFailure, CountedAsASimulationFailureTheRunGoesOn) {
  register_failing("test-nan-counted", FailingLine::How::nan_observation, 352);
  const fs::path dir = temp_dir("env_failure_counted");
  const RunResult result = train_on("test-nan-counted", dir, {"run.non_finite=simulation_failure"});
  EXPECT_TRUE(result.ok);
  const nlohmann::json s = summary_of(dir / "run");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["counters"]["simulation_failures"], 1);
}

TEST(EnvironmentFailure, AnExceptionEndsTheRunWithItsSummaryAndTheCheckpointItHad) {
  register_failing("test-throwing", FailingLine::How::throws, 450);
  const fs::path dir = temp_dir("env_failure_throws");
  const RunResult result = train_on("test-throwing", dir, {"run.checkpoint_every_steps=200"});
  EXPECT_FALSE(result.ok);
  const nlohmann::json s = summary_of(dir / "run");
  EXPECT_EQ(s["status"], "failed");
  const std::string message = s["message"];
  EXPECT_NE(message.find("environment 'test-throwing': env step 450 ("), std::string::npos) << message;
  EXPECT_NE(message.find(" phase of episode "), std::string::npos) << message;
  EXPECT_NE(message.find("step() threw: motor driver fault"), std::string::npos) << message;
  EXPECT_NE(message.find("the checkpoint of step 4"), std::string::npos) << message;  // 400 or a little past it
  EXPECT_NE(message.find("lnt train --resume " + (dir / "run").string()), std::string::npos) << message;
  // the environment's own exception, as it was, for a caller that raises it on
  try {
    std::rethrow_exception(result.environment_failure);
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "motor driver fault");
  }
  EXPECT_TRUE(fs::exists(dir / "run" / "checkpoints"));
}

TEST(EnvironmentFailure, AResumeForFewerStepsThanTakenIsRefusedAndWritesNothing) {
  const fs::path dir = temp_dir("resume_fewer");
  RunOptions options;
  options.progress = false;
  options.plots = false;
  std::ostringstream log;
  options.log = &log;
  const RunResult first = train_run(load_config(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml",
                                                {"run.output_dir=" + dir.string(), "run.name=run",
                                                 "run.total_steps=400", "lnt.parallel_updates=false"}),
                                    options);
  ASSERT_TRUE(first.ok);
  const std::string config_before = read_file(dir / "run" / "config.toml");
  try {
    resume_run(dir / "run", {"run.total_steps=100"}, options);
    FAIL() << "a resume for fewer steps was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run.total_steps=100 is fewer steps than the "), std::string::npos)
        << e.what();
  }
  // without a new budget, a finished run is complete, whatever its last episode's overshoot
  try {
    resume_run(dir / "run", {}, options);
    FAIL() << "a complete run was resumed";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("is complete: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("give a larger run.total_steps=N"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(dir / "run" / "config.toml"), config_before);
}

}  // namespace
}  // namespace lnt
