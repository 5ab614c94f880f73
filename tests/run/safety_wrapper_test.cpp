// The safety wrapper: driven step by step by a loop of the test's own with lnt's forward agent, it writes the
// progress.csv rows lnt train writes for the same seed (one protocol, two doors), under both protocols; its
// counters are its summary's; what it refuses (a hand-back, a reset inside an episode, a step after one ended);
// closed inside an episode it keeps the last checkpoint, closed at an episode's end it resumes.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/seeds.hpp"
#include "lnt/run/safety_wrapper.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::temp_dir;

ExperimentConfig gridworld(const fs::path& out, const std::string& name, std::vector<std::string> overrides = {}) {
  std::vector<std::string> all{"run.total_steps=3000", "run.eval_every_steps=500",   "run.eval_episodes=3",
                               "run.seed=4",           "lnt.parallel_updates=false", "run.output_dir=" + out.string(),
                               "run.name=" + name};
  all.insert(all.end(), overrides.begin(), overrides.end());
  ExperimentConfig config = load_config(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml", all);
  resolve_config(config);
  return config;
}

// progress.csv without the columns a wrapped run cannot share: the wall clock, and the forward loss
// (the caller's learner updates itself and keeps its loss).
std::string comparable_rows(const fs::path& run) {
  std::istringstream in(read_file(run / "progress.csv"));
  std::string line, rows;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cell_stream(line);
    for (std::string cell; std::getline(cell_stream, cell, ',');) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    if (keep.empty())
      for (const std::string& name : cells) keep.push_back(name != "wall_seconds" && name != "forward_loss");
    for (size_t i = 0; i < cells.size() && i < keep.size(); ++i)
      if (keep[i]) rows += cells[i] + ",";
    rows += "\n";
  }
  return rows;
}

// An SB3-shaped loop with lnt's own forward agent, built as lnt train builds it; to the budget, then close.
RunResult drive(SafetyWrapper& env, Agent& agent) {
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  std::vector<float> next(obs.size());
  Action action = Action::for_space(env.action_space());
  env.reset(0, obs);
  while (!env.ended()) {
    agent.act(obs, /*explore=*/true, action);
    const StepResult r = env.step(action, next);
    const SafetyStep& s = env.last_step();
    if (s.executed) {  // lnt train: observe, then update, at every forward step
      agent.observe({obs, action, r.reward, next, r.terminated});
      agent.update();
    } else if (s.teleported) {  // the paper's transition is stored, without an update
      agent.observe({obs, action, r.reward, next, false});
    }
    obs.swap(next);
    if (s.terminated || s.truncated) env.reset(0, obs);
  }
  return env.close();
}

// Q_min as high as keeps the run from stalling at the start, for early aborts in 3,000 steps without shared
// experience (the reset critic learns from reset phases only: the forward agent's learning must not differ).
void expect_same_rows_as_lnt_train(const std::vector<std::string>& protocol) {
  const fs::path dir = temp_dir("wrapper_rows_" + protocol[0].substr(protocol[0].find('=') + 1));
  std::vector<std::string> overrides = protocol;
  overrides.push_back("lnt.share_experience=false");
  const ExperimentConfig trained = gridworld(dir, "train", overrides);
  RunOptions quiet;
  quiet.progress = quiet.plots = false;
  const RunResult a = train_run(trained, quiet);
  ASSERT_TRUE(a.ok) << a.summary.message;

  const ExperimentConfig wrapped = gridworld(dir, "wrapped", overrides);
  std::unique_ptr<SafetyWrapper> env;
  std::unique_ptr<Agent> agent;
  SafetyWrapperOptions options;
  options.policy = [&agent](std::span<const float> o, Action& a) { agent->act(o, /*explore=*/false, a); };
  env = std::make_unique<SafetyWrapper>(wrapped, options);
  agent = make_agent(wrapped.forward, env->observation_space(), env->action_space(),
                     derived_seed(wrapped.run.seed, SeedUse::forward_agent), "forward");
  const RunResult b = drive(*env, *agent);
  ASSERT_TRUE(b.ok) << b.summary.message;
  EXPECT_EQ(b.summary.status, RunStatus::completed);

  EXPECT_GT(a.summary.counters.early_aborts, 0);  // the rows hold early aborts and reset phases
  EXPECT_GT(a.summary.counters.reset_steps, 0);
  EXPECT_EQ(comparable_rows(dir / "train"), comparable_rows(dir / "wrapped"));
  const nlohmann::json ca = a.summary.counters, cb = b.summary.counters;
  EXPECT_EQ(ca, cb);
  EXPECT_EQ(a.summary.final_eval.mean_return, b.summary.final_eval.mean_return);
  // the wrapper's counters are its summary's
  EXPECT_EQ(nlohmann::json(env->counters()), cb);
  fs::remove_all(dir);
}

TEST(SafetyWrapper, GivesTheRowsOfLntTrainForTheSameSeed) {
  expect_same_rows_as_lnt_train({"lnt.protocol=lnt", "lnt.safety=0.87", "run.seed=2"});
}

TEST(SafetyWrapper, GivesTheRowsOfLntTrainUnderThePapersProtocol) {
  expect_same_rows_as_lnt_train({"lnt.protocol=paper", "lnt.safety=0.97", "run.seed=4"});
}

TEST(SafetyWrapper, RefusesWhatNeedsLntsForwardAgent) {
  const fs::path dir = temp_dir("wrapper_refuses");
  try {
    SafetyWrapper env(gridworld(dir, "r", {"lnt.hand_back=true"}));
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lnt.hand_back = true needs lnt's forward agent"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "r")) << "nothing is written for a config refused";
  fs::remove_all(dir);
}

TEST(SafetyWrapper, EndsEpisodesItselfAndSaysWhy) {
  const fs::path dir = temp_dir("wrapper_episodes");
  SafetyWrapper env(gridworld(dir, "e", {"run.eval_every_steps=0"}));
  std::vector<float> obs(16), next(16);
  Action action = Action::for_space(env.action_space());
  EXPECT_THROW(env.step(action, next), UserError);  // before reset()
  env.reset(0, obs);
  env.reset(0, next);  // twice before a step: the same start
  EXPECT_EQ(obs, next);
  action.index = 2;  // right, away from the holes of row 1 at first
  env.step(action, obs);
  ASSERT_TRUE(env.last_step().executed);
  if (!env.last_step().truncated && !env.last_step().terminated) {
    try {
      env.reset(0, obs);
      FAIL() << "reset() inside an episode";
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find("reset() in the middle of a forward episode (1 steps)"), std::string::npos);
    }
  }
  // step until the wrapper ends the episode, then a step without reset() is refused
  for (int t = 0; t < 100 && !env.last_step().truncated && !env.last_step().terminated; ++t) env.step(action, obs);
  ASSERT_TRUE(env.last_step().truncated || env.last_step().terminated);
  EXPECT_THROW(env.step(action, obs), UserError);
  env.reset(0, obs);
  env.step(action, obs);
  const TrainerCounters before = env.counters();
  const RunResult& r = env.close();  // inside an episode
  EXPECT_EQ(r.summary.status, RunStatus::stopped);
  EXPECT_NE(r.summary.message.find("closed in the middle of episode"), std::string::npos) << r.summary.message;
  EXPECT_EQ(nlohmann::json(r.summary.counters), nlohmann::json(before));
  EXPECT_THROW(env.step(action, obs), UserError);  // the run has ended
  fs::remove_all(dir);
}

TEST(SafetyWrapper, ClosedAtAnEpisodesEndResumesFromItsCheckpoint) {
  const fs::path dir = temp_dir("wrapper_resume");
  const ExperimentConfig config = gridworld(dir, "w", {"run.eval_every_steps=0"});
  std::vector<float> obs(16);
  Action action = Action::for_space(Space::discrete(4));
  int64_t episodes = 0;
  {
    SafetyWrapper env(config);
    env.reset(0, obs);
    for (int ended = 0; ended < 3;) {
      action.index = (action.index + 1) % 4;
      env.step(action, obs);
      if (env.last_step().truncated || env.last_step().terminated) {
        env.reset(0, obs);  // to the episode's end: a close there keeps its checkpoint
        ++ended;
      }
    }
    episodes = env.counters().episodes;
    const RunResult& r = env.close();
    EXPECT_EQ(r.summary.status, RunStatus::stopped) << r.summary.message;
    EXPECT_TRUE(fs::exists(dir / "w" / "checkpoints"));
  }
  SafetyWrapperOptions options;
  options.resume = dir / "w";
  SafetyWrapper env(config, options);
  EXPECT_EQ(env.counters().episodes, episodes + 1);  // the next episode has begun, at its first proposal
  env.reset(0, obs);
  env.step(action, obs);
  EXPECT_TRUE(env.close().summary.resumed);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
