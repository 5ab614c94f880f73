// A run's callbacks: the list calls every callback and names the first that
// stopped, one that throws becomes a CallbackError naming it; StopOnReturn over
// scripted evaluations; and on the 4x4 gridworld, the order of the calls, a
// stopped and resumed run getting the calls of one never stopped, a stop and a
// throw written into the summary, and KeepBestExport keeping the best policy.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "lnt/config/config.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/deploy/export_folder.hpp"
#include "lnt/deploy/keep_best_export.hpp"
#include "lnt/run/callbacks.hpp"
#include "lnt/run/run.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::temp_dir;

// What a scripted callback does at its calls.
struct Script : Callback {
  std::string who;
  bool stop_at_episode = false;  // false from on_episode
  bool throw_at_evaluation = false;
  int episodes = 0;
  explicit Script(std::string name) : who(std::move(name)) {}
  std::string name() const override { return who; }
  bool on_episode(RunContext&, const EpisodeRecord&) override {
    ++episodes;
    return !stop_at_episode;
  }
  bool on_evaluation(RunContext&, const EvalResult&) override {
    if (throw_at_evaluation) throw std::runtime_error("disk of figures full");
    return true;
  }
  nlohmann::json state() const override { return {{"episodes", episodes}}; }
  void load_state(const nlohmann::json& s) override { episodes = s.at("episodes"); }
};

TEST(CallbackList, CallsEveryCallbackAndNamesTheFirstThatStopped) {
  ExperimentConfig config;
  TrainerCounters counters;
  counters.env_steps = 77;
  RunContext run(config, counters, /*forward=*/nullptr, "/nowhere", false);
  auto a = std::make_shared<Script>("a"), b = std::make_shared<Script>("b"), c = std::make_shared<Script>("c");
  b->stop_at_episode = c->stop_at_episode = true;
  CallbackList list({a, b, c});
  EXPECT_FALSE(list.on_episode(run, EpisodeRecord{}));
  EXPECT_EQ(a->episodes + b->episodes + c->episodes, 3);  // c was called although b had said stop
  ASSERT_TRUE(run.stop_requested());
  EXPECT_EQ(run.stopped_by(), "callback 'b' (on_episode)");

  // a throw: CallbackError naming the callback, the call and the env step, the callback's own nested
  a->throw_at_evaluation = true;
  try {
    list.on_evaluation(run, EvalResult{});
    FAIL() << "no CallbackError";
  } catch (const CallbackError& e) {
    EXPECT_STREQ(e.what(), "callback 'a' threw in on_evaluation after env step 77: disk of figures full");
    try {
      std::rethrow_if_nested(e);
      FAIL() << "nothing nested";
    } catch (const std::runtime_error& own) {
      EXPECT_STREQ(own.what(), "disk of figures full");
    }
  }

  // states by position and name: a renamed or missing one starts afresh, and is named
  const nlohmann::json saved = list.state();
  EXPECT_EQ(saved.dump(), R"([{"name":"a","state":{"episodes":1}},{"name":"b","state":{"episodes":1}},)"
                          R"({"name":"c","state":{"episodes":1}}])");
  auto a2 = std::make_shared<Script>("a"), x = std::make_shared<Script>("x");
  CallbackList again({a2, x});
  EXPECT_EQ(again.restore(saved), std::vector<std::string>{"x"});
  EXPECT_EQ(a2->episodes, 1);
  EXPECT_EQ(x->episodes, 0);
}

TEST(StopOnReturn, StopsWhenTheMeanOfTheLastKEvaluationsReachesTheThreshold) {
  ExperimentConfig config;
  TrainerCounters counters;
  RunContext run(config, counters, /*forward=*/nullptr, "/nowhere", false);
  StopOnReturn stop(5.0, 3);
  const auto eval = [](double r) {
    EvalResult e;
    e.mean_return = r;
    return e;
  };
  EXPECT_TRUE(stop.on_evaluation(run, eval(9.0)));  // one evaluation is not three
  EXPECT_TRUE(stop.on_evaluation(run, eval(0.0)));
  EXPECT_TRUE(stop.on_evaluation(run, eval(5.9)));   // (9 + 0 + 5.9) / 3 = 4.97
  EXPECT_FALSE(stop.on_evaluation(run, eval(9.2)));  // the last three: (0 + 5.9 + 9.2) / 3 = 5.03
  EXPECT_DOUBLE_EQ(*stop.last_k_mean(), (0.0 + 5.9 + 9.2) / 3.0);
  StopOnReturn resumed(5.0, 3);
  resumed.load_state(stop.state());
  EXPECT_DOUBLE_EQ(*resumed.last_k_mean(), *stop.last_k_mean());
  EXPECT_THROW(StopOnReturn(1.0, 0), UserError);
}

// Every call a run makes, as text: "step N", "eval N", "episode E N", "checkpoint N".
struct Recorder : Callback {
  std::vector<std::string> calls;
  std::string name() const override { return "recorder"; }
  bool on_step(RunContext&, const StepEvent& s) override {
    calls.push_back("step " + std::to_string(s.env_step) + " " + s.phase);
    return true;
  }
  bool on_evaluation(RunContext& run, const EvalResult& e) override {
    std::ostringstream line;
    line << "eval " << run.counters().env_steps << " " << e.mean_return;
    calls.push_back(line.str());
    return true;
  }
  bool on_episode(RunContext& run, const EpisodeRecord& r) override {
    calls.push_back("episode " + std::to_string(r.episode) + " " + std::to_string(run.counters().env_steps) +
                    (run.evaluation() ? " evaluated" : ""));
    return true;
  }
  void on_checkpoint(RunContext& run) override {
    calls.push_back("checkpoint " + std::to_string(run.counters().env_steps));
  }
};

std::vector<std::string> overrides_for(const fs::path& dir, int64_t steps) {
  return {"run.output_dir=" + dir.string(),
          "run.name=run",
          "run.total_steps=" + std::to_string(steps),
          "run.eval_every_steps=400",
          "run.checkpoint_every_steps=1000",
          "run.check_env=false",
          "lnt.parallel_updates=false",
          "forward.learning_starts=100",
          "reset.learning_starts=100"};
}

RunResult train_with(const fs::path& dir, int64_t steps, std::vector<std::shared_ptr<Callback>> callbacks,
                     std::function<bool()> should_stop = {}) {
  RunOptions options;
  options.progress = false;
  options.plots = false;
  static std::ostringstream log;
  options.log = &log;
  options.callbacks = std::move(callbacks);
  options.should_stop = std::move(should_stop);
  return train_run(load_config(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml", overrides_for(dir, steps)), options);
}

std::vector<std::string> without_checkpoints(const std::vector<std::string>& calls) {
  std::vector<std::string> kept;
  std::copy_if(calls.begin(), calls.end(), std::back_inserter(kept),
               [](const std::string& c) { return c.rfind("checkpoint", 0) != 0; });
  return kept;
}

TEST(RunCallbacks, AResumedRunGetsTheCallsOfARunNeverStopped) {
  const fs::path dir = temp_dir("callbacks_resume");
  auto whole = std::make_shared<Recorder>();
  ASSERT_TRUE(train_with(dir / "whole", 2400, {whole}).ok);
  // the order within an episode: its evaluation, then the episode; a checkpoint after both
  const auto at = [&](const std::string& prefix) {
    return std::find_if(whole->calls.begin(), whole->calls.end(),
                        [&](const std::string& c) { return c.rfind(prefix, 0) == 0; }) -
           whole->calls.begin();
  };
  const auto first_eval = at("eval ");
  ASSERT_LT(first_eval, static_cast<long>(whole->calls.size()));
  EXPECT_EQ(whole->calls[first_eval + 1].find(" evaluated"), whole->calls[first_eval + 1].size() - 10)
      << whole->calls[first_eval + 1];
  const auto first_checkpoint = at("checkpoint ");
  ASSERT_LT(first_checkpoint, static_cast<long>(whole->calls.size()));
  EXPECT_EQ(whole->calls[first_checkpoint - 1].rfind("episode ", 0), 0u) << whole->calls[first_checkpoint - 1];

  auto first = std::make_shared<Recorder>();
  auto part = [&] { return first->calls.size() > 1500; };  // stopped by the caller, about half-way
  const RunResult stopped = train_with(dir / "split", 2400, {first}, part);
  ASSERT_EQ(stopped.summary.status, RunStatus::interrupted);
  auto second = std::make_shared<Recorder>();
  RunOptions options;
  options.progress = false;
  options.plots = false;
  std::ostringstream log;
  options.log = &log;
  options.callbacks = {second};
  ASSERT_TRUE(resume_run(dir / "split" / "run", {}, options).ok) << log.str();
  std::vector<std::string> both = without_checkpoints(first->calls);
  for (const std::string& c : without_checkpoints(second->calls)) both.push_back(c);
  EXPECT_EQ(both, without_checkpoints(whole->calls));
  fs::remove_all(dir);
}

TEST(RunCallbacks, AStopIsAFinishedRunAndAThrowAFailedOne) {
  const fs::path dir = temp_dir("callbacks_stop");
  auto stop = std::make_shared<Script>("enough");
  stop->stop_at_episode = true;
  const RunResult stopped = train_with(dir / "a", 2400, {stop});
  EXPECT_TRUE(stopped.ok);
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "a" / "run" / "summary.json"));
  EXPECT_EQ(s["status"], "stopped");
  EXPECT_EQ(s["counters"]["episodes"], 1);
  EXPECT_NE(s["message"].get<std::string>().find("stopped by callback 'enough' (on_episode) at step "),
            std::string::npos)
      << s["message"];
  EXPECT_TRUE(fs::exists(dir / "a" / "run" / "checkpoints" / "trainer.json"));

  auto thrower = std::make_shared<Script>("figures");
  thrower->throw_at_evaluation = true;
  const RunResult failed = train_with(dir / "b", 2400, {thrower});
  EXPECT_FALSE(failed.ok);
  ASSERT_TRUE(failed.callback_failure);
  EXPECT_FALSE(failed.environment_failure);
  const nlohmann::json f = nlohmann::json::parse(read_file(dir / "b" / "run" / "summary.json"));
  EXPECT_EQ(f["status"], "failed");
  const std::string message = f["message"];
  EXPECT_EQ(message.rfind("callback 'figures' threw in on_evaluation after env step 4", 0), 0u) << message;
  EXPECT_NE(message.find("disk of figures full; no checkpoint was written yet: fix the callback"), std::string::npos)
      << message;
  EXPECT_THROW(std::rethrow_exception(failed.callback_failure), std::runtime_error);
  fs::remove_all(dir);
}

TEST(RunCallbacks, KeepBestExportKeepsThePolicyOfTheBestEvaluation) {
  const fs::path dir = temp_dir("callbacks_best");
  auto best = std::make_shared<KeepBestExport>(dir / "best");
  const RunResult result = train_with(dir, 3000, {best});
  ASSERT_TRUE(result.ok);
  // the best of the periodic evaluations in progress.csv (eval_return, where evaluated)
  std::istringstream csv(read_file(dir / "run" / "progress.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const size_t col = std::find(header.begin(), header.end(), "eval_return") - header.begin();
  ASSERT_LT(col, header.size());
  double max_return = -1e300;
  int evaluations = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    for (std::stringstream r(line); std::getline(r, line, ',');) cells.push_back(line);
    if (col < cells.size() && !cells[col].empty()) {
      max_return = std::max(max_return, std::stod(cells[col]));
      ++evaluations;
    }
  }
  ASSERT_GE(evaluations, 5);
  ASSERT_TRUE(best->best_return());
  EXPECT_DOUBLE_EQ(*best->best_return(), max_return);
  const nlohmann::json kept = nlohmann::json::parse(read_file(KeepBestExport::best_file(dir / "best")));
  EXPECT_DOUBLE_EQ(kept["mean_return"].get<double>(), max_return);
  EXPECT_EQ(kept["env_steps"], best->best_env_steps());
  EXPECT_TRUE(is_export_folder(dir / "best"));
  EXPECT_FALSE(fs::exists(dir / "best.tmp"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
