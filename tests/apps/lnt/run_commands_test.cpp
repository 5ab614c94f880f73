// `lnt train`, `lnt eval`: the run folder, resuming, signals, two threads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lnt/run/run_folder.hpp"
#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

TEST(Cli, TrainWritesTheRunFolderAndNeverOverwritesARun) {
  const fs::path dir = temp_dir("train");
  const std::string args = "train " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-lnt.toml run.total_steps=600 "
                           "run.eval_every_steps=200 run.name=tiny --no-plots run.output_dir=" +
                           dir.string();
  const Output out = lnt(args);
  ASSERT_EQ(out.code, 0) << out.text;
  const fs::path run = dir / "tiny";
  for (const char* f : {"config.toml", "progress.csv", "summary.json", "checkpoints/forward.pt", "checkpoints/reset.pt",
                        "checkpoints/trainer.json"})
    EXPECT_TRUE(fs::exists(run / f)) << f;

  std::vector<std::string> expected;
  for (const auto& c : progress_columns()) expected.push_back(c.name);
  EXPECT_EQ(csv_header(run / "progress.csv"), expected);
  std::ifstream in(run / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(csv_rows(run / "progress.csv"), s["counters"]["episodes"].get<int64_t>());
  EXPECT_GE(s["counters"]["env_steps"].get<int64_t>(), 600);
  EXPECT_EQ(s["grid"]["aborts_by_cell"].size(), 16u);

  // a second run into the same folder is refused, and leaves the first intact
  const auto before = fs::file_size(run / "progress.csv");
  const Output again = lnt(args);
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.text.find("already holds a run"), std::string::npos) << again.text;
  EXPECT_EQ(fs::file_size(run / "progress.csv"), before);

  // the resolved config reproduces the run
  const Output eval = lnt("eval " + run.string() + " --episodes 2");
  EXPECT_EQ(eval.code, 0) << eval.text;
  EXPECT_NE(eval.text.find("success rate"), std::string::npos);
  fs::remove_all(dir);
}

// Stop a run, resume it with a larger budget: the same numbers as never stopping.
TEST(Cli, ResumedRunEqualsAnUninterruptedOne) {
  const fs::path dir = temp_dir("resume");
  const std::string common = "train " LNT_SOURCE_DIR
                             "/configs/gridworld4x4-lnt.toml run.eval_every_steps=300 "
                             "reset.learning_starts=100 forward.learning_starts=100 --no-plots --no-progress "
                             "run.output_dir=" +
                             dir.string();
  const auto [sa, sb] = expect_resume_equals_straight(dir, common, 1500, 700);
  EXPECT_EQ(sa["final_eval"], sb["final_eval"]);
  EXPECT_TRUE(sb["resumed"].get<bool>());

  // anything but the budget and bookkeeping would make it another run
  const Output changed = lnt("train --resume " + (dir / "stopped").string() + " lnt.safety=0.5");
  EXPECT_EQ(changed.code, 2);
  EXPECT_NE(changed.text.find("a resumed run may change only"), std::string::npos) << changed.text;
  EXPECT_EQ(lnt("train --resume " + (dir / "nothing").string()).code, 2);
  fs::remove_all(dir);
}

// The failure critic is part of the checkpoint: a resumed run with it equals an uninterrupted one.
TEST(Cli, ARunWithTheFailureCriticResumesExactly) {
  const fs::path dir = temp_dir("resume_failure");
  const std::string common = "train " LNT_SOURCE_DIR
                             "/configs/gridworld4x4-lnt.toml run.eval_every_steps=300 "
                             "reset.learning_starts=100 forward.learning_starts=100 failure.enabled=true "
                             "failure.learning_starts=100 failure.abort_starts=300 failure.hidden=[16,16] "
                             "failure.batch_size=16 --no-plots --no-progress run.output_dir=" +
                             dir.string();
  const auto [sa, sb] = expect_resume_equals_straight(dir, common, 1500, 700);
  EXPECT_TRUE(fs::exists(dir / "stopped" / "checkpoints" / "failure.pt"));
  EXPECT_GT(sa["counters"]["aborts_by_failure_critic"].get<int64_t>(), 0);  // it vetoed, so its state mattered

  // lnt plot draws the steps from each abort to the fall after it, beside a run that never aborted
  ASSERT_EQ(lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-status_quo.toml run.total_steps=300 --no-plots "
                "--no-progress run.name=sq run.output_dir=" +
                dir.string())
                .code,
            0);
  const Output plot =
      lnt("plot " + (dir / "straight").string() + " " + (dir / "sq").string() + " --out " + (dir / "compare").string());
  ASSERT_EQ(plot.code, 0) << plot.text;
  // with --out, each run's plots go into OUT/RUN: no run's own plots/ is written
  EXPECT_TRUE(fs::exists(dir / "compare" / "straight" / "abort_falls.png")) << plot.text;
  EXPECT_FALSE(fs::exists(dir / "straight" / "plots")) << plot.text;
  // the share that fell is split by the critic that vetoed, with the counts of the run's counters
  const int64_t by_failure = sa["counters"]["aborts_by_failure_critic"].get<int64_t>();
  const int64_t by_reset = sa["counters"]["early_aborts"].get<int64_t>() - by_failure;
  EXPECT_NE(plot.text.find("after failure critic: "), std::string::npos) << plot.text;
  EXPECT_NE(plot.text.find(" of " + std::to_string(by_failure) + " fell"), std::string::npos) << plot.text;
  const size_t alone = plot.text.find("after reset critics alone: ");
  if (by_reset > 0) {
    EXPECT_NE(plot.text.find(" of " + std::to_string(by_reset) + " fell", alone), std::string::npos) << plot.text;
  } else {
    EXPECT_EQ(alone, std::string::npos) << plot.text;
  }
  EXPECT_FALSE(fs::exists(dir / "compare" / "sq" / "abort_falls.png")) << plot.text;
  EXPECT_TRUE(fs::exists(dir / "compare" / "sq" / "training.png")) << plot.text;
  EXPECT_TRUE(fs::exists(dir / "compare" / "abort_falls.png")) << plot.text;
  // one run with --out: its plots into OUT itself
  const Output one = lnt("plot " + (dir / "sq").string() + " --out " + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.text;
  EXPECT_TRUE(fs::exists(dir / "one" / "training.png")) << one.text;
  EXPECT_FALSE(fs::exists(dir / "sq" / "plots")) << one.text;
  fs::remove_all(dir);
}

TEST(Cli, ASignalStopsARunWithItsCheckpointAndSummaryAndItResumes) {
  const fs::path dir = temp_dir("signal");
  const fs::path run = dir / "long";
  // far more steps than it can take: SIGTERM once its progress.csv exists
  const Output out = lnt_stopped_by_sigterm("train " LNT_SOURCE_DIR
                                            "/configs/gridworld4x4-lnt.toml "
                                            "run.total_steps=100000000 run.name=long --no-plots --no-progress "
                                            "run.output_dir=" +
                                                dir.string() + " 2>&1",
                                            run / "progress.csv");
  EXPECT_NE(out.text.find("exit=143"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("stopped by signal 15"), std::string::npos) << out.text;
  std::ifstream in(run / "summary.json");
  ASSERT_TRUE(in) << out.text;
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["status"], "interrupted");
  const int64_t steps = summary["counters"]["env_steps"].get<int64_t>();
  EXPECT_GT(steps, 0);
  EXPECT_LT(steps, 100000000);
  EXPECT_EQ(csv_rows(run / "progress.csv"), summary["counters"]["episodes"].get<int64_t>());
  // the checkpoint is the one written at the stop: the run goes on from there
  const Output resumed =
      lnt("train --resume " + run.string() + " --no-plots --no-progress run.total_steps=" + std::to_string(steps + 50));
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  std::ifstream again(run / "summary.json");
  const nlohmann::json done = nlohmann::json::parse(again);
  EXPECT_EQ(done["status"], "completed");
  EXPECT_GE(done["counters"]["env_steps"].get<int64_t>(), steps + 50);
  fs::remove_all(dir);
}

// The two agents updating on two threads, sharing the critics' work, give the numbers of one thread:
// DDQN on the gridworld, SAC with K = 5 reset critics on the cheetah, and the cheetah with the
// failure critic, which then updates after the forward agent on its thread, beside the reset agent.
// So does one agent updating with the worker's help: the status quo, and LNT's agents without
// shared experience (each updates alone, the reset agent also while it waits).
TEST(Cli, ParallelUpdatesEqualSequentialOnes) {
  const fs::path dir = temp_dir("parallel");
  const std::string cheetah = LNT_SOURCE_DIR
      "/configs/cliff-cheetah-lnt.toml run.total_steps=700 env.horizon=50 forward.hidden=[32,32] "
      "reset.hidden=[32,32] forward.batch_size=16 reset.batch_size=16";
  const std::vector<std::string> runs{
      LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml run.total_steps=1500", cheetah,
      cheetah +
          " failure.enabled=true failure.hidden=[32,32] failure.batch_size=16 failure.learning_starts=100 "
          "failure.abort_starts=200",
      cheetah + " lnt.mode=status_quo", cheetah + " lnt.share_experience=false"};
  for (const std::string& run : runs) {
    const std::string common = "train " + run +
                               " reset.learning_starts=100 forward.learning_starts=100 --no-plots --no-progress "
                               "--overwrite run.output_dir=" +
                               dir.string();
    ASSERT_EQ(lnt(common + " run.name=two lnt.parallel_updates=true").code, 0) << run;
    ASSERT_EQ(lnt(common + " run.name=one lnt.parallel_updates=false").code, 0) << run;
    const auto rows = rows_without_time(dir / "two" / "progress.csv");
    EXPECT_GE(rows.size(), 5u) << run;
    EXPECT_EQ(rows, rows_without_time(dir / "one" / "progress.csv")) << run;
  }
  fs::remove_all(dir);
}

// lnt.real_time_hz: the steps go at the control rate, the learner updates beside them, and the run
// folder records the clock and the learner; it resumes with both; what it cannot run is refused.
TEST(Cli, TheRealTimeLoopPacesTheStepsLearnsBesideThemAndResumes) {
  const fs::path dir = temp_dir("real-time");
  const std::string common =
      "train " LNT_SOURCE_DIR
      "/configs/cliff-cheetah-lnt.toml env.horizon=100 forward.hidden=[32,32] reset.hidden=[32,32] "
      "forward.batch_size=16 reset.batch_size=16 reset.learning_starts=100 forward.learning_starts=100 "
      "run.eval_every_steps=300 run.eval_episodes=1 run.checkpoint_every_steps=300 lnt.real_time_hz=500 "
      "--no-plots --no-progress run.name=rt run.output_dir=" +
      dir.string();
  const Output out = lnt(common + " run.total_steps=600");
  ASSERT_EQ(out.code, 0) << out.text;
  const fs::path run = dir / "rt";
  auto summary = [&] {
    std::ifstream in(run / "summary.json");
    return nlohmann::json::parse(in);
  };
  const nlohmann::json s = summary();
  const nlohmann::json& rt = s["real_time"];
  const int64_t steps = s["counters"]["env_steps"].get<int64_t>();
  EXPECT_EQ(rt["control_hz"], 500.0);
  EXPECT_EQ(rt["ticks"].get<int64_t>(), steps);  // every env step on the clock
  // each step has a latency but the first and those after a hold (hard resets, evaluations, checkpoints)
  EXPECT_EQ(rt["latency_ms"]["count"].get<int64_t>(), steps - 1 - rt["holds"].get<int64_t>());
  EXPECT_GE(rt["holds"].get<int64_t>(), 1);  // the evaluation and checkpoint at step 300
  EXPECT_GT(rt["learner"]["agents"]["forward"]["updates"].get<int64_t>(), 0);
  EXPECT_GT(rt["learner"]["agents"]["reset"]["updates"].get<int64_t>(), 0);
  EXPECT_GT(rt["learner"]["updates_per_env_step"].get<double>(), 0.0);
  EXPECT_GE(csv_rows(run / "control.csv"), 1);
  EXPECT_EQ(csv_rows(run / "progress.csv"), s["counters"]["episodes"].get<int64_t>());

  const Output resumed = lnt("train --resume " + run.string() + " run.total_steps=900 --no-plots --no-progress");
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  const nlohmann::json r = summary();
  EXPECT_TRUE(r["resumed"].get<bool>());
  EXPECT_EQ(r["real_time"]["ticks"].get<int64_t>(), r["counters"]["env_steps"].get<int64_t>());
  EXPECT_GE(r["real_time"]["learner"]["agents"]["forward"]["updates"].get<int64_t>(),
            rt["learner"]["agents"]["forward"]["updates"].get<int64_t>());

  const Output failure = lnt(common + " run.total_steps=600 --overwrite failure.enabled=true");
  EXPECT_EQ(failure.code, 2);
  EXPECT_NE(failure.text.find("lnt.real_time_hz: the real-time loop does not run the failure critic"),
            std::string::npos)
      << failure.text;
  const Output ddqn = lnt("train " LNT_SOURCE_DIR
                          "/configs/gridworld4x4-lnt.toml lnt.real_time_hz=50 --overwrite "
                          "--no-plots run.name=g run.output_dir=" +
                          dir.string());
  EXPECT_EQ(ddqn.code, 2);
  EXPECT_NE(ddqn.text.find("makes none (ActingCopies"), std::string::npos) << ddqn.text;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt

namespace lnt {
namespace {

// A results folder is data: a plugin its plugins.txt names runs only when the user names or trusts it,
// and reading tables, summaries and status loads none.
TEST(Cli, AFoldersRecordedPluginRunsOnlyWhenNamedOrTrusted) {
  const fs::path dir = temp_dir("recorded_plugins");
  fs::copy(LNT_SOURCE_DIR "/results/pendulum", dir / "pendulum", fs::copy_options::recursive);
  const fs::path run = dir / "pendulum" / "pendulum-sac-seed0";
  for (const fs::path& folder : {dir / "pendulum", run})
    std::ofstream(folder / "plugins.txt") << LNT_MARKER_PLUGIN << "\n";
  const fs::path marker = dir / "marker";
  const std::string env = "LNT_TEST_MARKER='" + marker.string() + "' ";
  auto lnt_with_marker = [&](const std::string& args) { return shell(env + LNT_BINARY + " " + args); };

  const Output collect = lnt_with_marker("sweep --collect '" + (dir / "pendulum").string() + "'");
  EXPECT_EQ(collect.code, 0) << collect.text;
  const Output status = lnt_with_marker("sweep --status '" + (dir / "pendulum").string() + "'");
  EXPECT_EQ(status.code, 0) << status.text;
  EXPECT_FALSE(fs::exists(marker)) << "reading a table or a status ran a folder's plugin";

  const Output eval = lnt_with_marker("eval '" + run.string() + "' --episodes 1");
  EXPECT_EQ(eval.code, 2) << eval.text;
  EXPECT_NE(eval.text.find("records the plugin '" LNT_MARKER_PLUGIN "'"), std::string::npos) << eval.text;
  EXPECT_NE(eval.text.find("--trust-plugins"), std::string::npos) << eval.text;
  EXPECT_FALSE(fs::exists(marker)) << "an untrusted plugin ran";

  fs::create_directories(dir / "no-run");  // a folder that holds no run says so, and loads nothing
  std::ofstream(dir / "no-run" / "plugins.txt") << LNT_MARKER_PLUGIN << "\n";
  const Output no_run = lnt_with_marker("eval '" + (dir / "no-run").string() + "'");
  EXPECT_EQ(no_run.code, 2) << no_run.text;
  EXPECT_FALSE(fs::exists(marker)) << no_run.text;

  // named or trusted, it is loaded (a results folder keeps no checkpoint, which eval then says)
  const Output named = lnt_with_marker("--plugin '" LNT_MARKER_PLUGIN "' eval '" + run.string() + "' --episodes 1");
  EXPECT_NE(named.text.find("has no checkpoint"), std::string::npos) << named.text;
  EXPECT_TRUE(fs::exists(marker));
  fs::remove(marker);
  const Output trusted = lnt_with_marker("--trust-plugins eval '" + run.string() + "' --episodes 1");
  EXPECT_NE(trusted.text.find("has no checkpoint"), std::string::npos) << trusted.text;
  EXPECT_TRUE(fs::exists(marker));
}

}  // namespace
}  // namespace lnt

namespace lnt {
namespace {

// The line a run ends with: the deployed return beside idle's, success where the task defines it, numbers
// rounded to what they mean; and the finished run folder keeps no lock file.
TEST(Cli, ARunEndsWithItsDeployedReturnBesideIdlesAndLeavesNoLock) {
  const fs::path dir = temp_dir("end_of_run");
  const Output grid = lnt("train " LNT_SOURCE_DIR
                          "/configs/gridworld4x4-lnt.toml run.total_steps=900 "
                          "run.eval_every_steps=300 --no-plots --no-progress run.name=grid run.output_dir=" +
                          dir.string());
  ASSERT_EQ(grid.code, 0) << grid.text;
  EXPECT_NE(grid.text.find("| deployed return "), std::string::npos) << grid.text;
  EXPECT_NE(grid.text.find(" (idle -30.0), last 3 evaluations "), std::string::npos) << grid.text;
  EXPECT_NE(grid.text.find("| success "), std::string::npos) << grid.text;
  EXPECT_EQ(grid.text.find("333333"), std::string::npos) << grid.text;
  EXPECT_FALSE(fs::exists(dir / "grid" / "lnt.lock"));
  // the hopper has no success to speak of
  const Output hopper = lnt("train " LNT_SOURCE_DIR
                            "/configs/hopper-status_quo.toml run.total_steps=10 "
                            "forward.learning_starts=5 run.eval_episodes=1 --no-plots --no-progress run.name=hopper "
                            "run.output_dir=" +
                            dir.string());
  ASSERT_EQ(hopper.code, 0) << hopper.text;
  EXPECT_NE(hopper.text.find("| deployed return "), std::string::npos) << hopper.text;
  EXPECT_EQ(hopper.text.find("success"), std::string::npos) << hopper.text;
}

}  // namespace
}  // namespace lnt

namespace lnt {
namespace {

// lnt eval runs the run's own evaluation episodes: with as many of them, its JSON is the summary's final
// evaluation, and idle's beside it.
TEST(Cli, EvalGivesTheDeployedAndTheIdleReturnAsTheSummaryHasThem) {
  const fs::path dir = temp_dir("eval_json");
  const Output train = lnt("train " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-lnt.toml run.total_steps=1500 "
                           "run.eval_episodes=3 --no-plots --no-progress run.name=run run.output_dir=" +
                           dir.string());
  ASSERT_EQ(train.code, 0) << train.text;
  const Output eval = lnt("eval " + (dir / "run").string() + " --episodes 3 --json");
  ASSERT_EQ(eval.code, 0) << eval.text;
  const nlohmann::json e = nlohmann::json::parse(eval.text);
  const nlohmann::json s = nlohmann::json::parse(read_file(dir / "run" / "summary.json"));
  EXPECT_EQ(e["deployed"], s["final_eval"]);
  EXPECT_EQ(e["idle"], s["idle_eval"]);
  const Output text = lnt("eval " + (dir / "run").string() + " --episodes 3");
  EXPECT_NE(text.text.find("idle (zero action): mean return -30.0"), std::string::npos) << text.text;
}

}  // namespace
}  // namespace lnt
