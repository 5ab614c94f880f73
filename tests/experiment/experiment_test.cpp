// End to end through the lnt binary: exit codes and messages for bad input,
// the run folder's files, and a learning test with a tiny budget.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "lnt/experiment/run_folder.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

struct Output {
  int code;
  std::string text;
};

// Run the lnt binary with arguments (shell syntax), capturing stdout and stderr.
Output lnt(const std::string& args, const std::filesystem::path& cwd = {}) {
  std::string command = std::string(LNT_BINARY) + " " + args + " 2>&1";
  if (!cwd.empty()) command = "cd '" + cwd.string() + "' && " + command;
  FILE* pipe = popen(command.c_str(), "r");
  std::string text;
  std::array<char, 4096> buffer{};
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) text.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lnt_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> csv_header(const fs::path& file) {
  std::ifstream in(file);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> out;
  std::stringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

int64_t csv_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  int64_t n = -1;
  while (std::getline(in, line)) ++n;
  return n;
}

TEST(Cli, EveryMalformedFixtureExitsTwoWithItsMessage) {
  const fs::path cwd = temp_dir("fixtures");  // where a run would land if a fixture were accepted
  for (const auto& entry : fs::directory_iterator(fs::path(LNT_SOURCE_DIR) / "tests/fixtures/bad_configs")) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string expect = first.substr(std::string("# expect: ").size());
    const Output out = lnt("train '" + entry.path().string() + "'", cwd);
    EXPECT_EQ(out.code, 2) << entry.path() << "\n" << out.text;
    EXPECT_NE(out.text.find("error: "), std::string::npos) << out.text;
    EXPECT_NE(out.text.find(expect), std::string::npos) << entry.path() << "\n" << out.text;
    EXPECT_EQ(out.text.find("terminate called"), std::string::npos) << out.text;
  }
  EXPECT_TRUE(fs::is_empty(cwd)) << "a malformed config started a run";
  fs::remove_all(cwd);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(lnt("").code, 2);
  EXPECT_EQ(lnt("fly").code, 2);
  EXPECT_EQ(lnt("train").code, 2);
  const Output missing = lnt("train /nonexistent/config.toml");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.text.find("'/nonexistent/config.toml' does not exist"), std::string::npos);
  const Output bad_override = lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml lnt.safety=2");
  EXPECT_EQ(bad_override.code, 2);
  EXPECT_NE(bad_override.text.find("lnt.safety = 2 is out of range"), std::string::npos);
  const Output huge = lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml forward.buffer_size=4294967296");
  EXPECT_EQ(huge.code, 2);
  EXPECT_NE(huge.text.find("forward.buffer_size = 4294967296 needs"), std::string::npos) << huge.text;
  const Output ddqn_on_box = lnt("train " LNT_SOURCE_DIR "/configs/pendulum-sac.toml forward.algo=ddqn");
  EXPECT_EQ(ddqn_on_box.code, 2);
  EXPECT_NE(ddqn_on_box.text.find("forward.algo = \"ddqn\" needs a discrete action space"), std::string::npos)
      << ddqn_on_box.text;
  const Output sac_on_grid = lnt("train " LNT_SOURCE_DIR "/configs/pendulum-sac.toml env.name=gridworld-4x4");
  EXPECT_EQ(sac_on_grid.code, 2);
  EXPECT_NE(sac_on_grid.text.find("needs a box action space"), std::string::npos) << sac_on_grid.text;
  EXPECT_EQ(lnt("plot /nonexistent-run").code, 2);
  EXPECT_EQ(lnt("eval /nonexistent-run").code, 2);
  EXPECT_EQ(lnt("--help").code, 0);
}

// Not a speed check (those are runs reported in the README): the bench runs and reports its figures.
TEST(Cli, BenchReportsItsFigures) {
  const fs::path json = fs::temp_directory_path() / ("lnt_bench_" + std::to_string(getpid()) + ".json");
  const Output out = lnt("bench --seconds 0.1 --obs 3 --act 1 --json " + json.string());
  ASSERT_EQ(out.code, 0) << out.text;
  EXPECT_NE(out.text.find("GFLOP/s"), std::string::npos) << out.text;
  std::ifstream in(json);
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["batches"].size(), 2u);
  for (const auto& row : report["batches"])
    for (const char* key : {"sac_updates_per_second", "lnt_sac_steps_per_second", "td3_updates_per_second",
                            "lnt_td3_steps_per_second", "sac_fraction_of_gemm_ceiling"})
      EXPECT_GT(row[key].get<double>(), 0.0) << key;
  fs::remove(json);
}

TEST(Cli, EnvsListsTheRegistryWithDimensions) {
  const Output out = lnt("envs");
  EXPECT_EQ(out.code, 0);
  EXPECT_NE(out.text.find("gridworld-4x4"), std::string::npos);
  EXPECT_NE(out.text.find("Box(64)"), std::string::npos);
  EXPECT_NE(out.text.find("Discrete(4)"), std::string::npos);
}

TEST(Cli, TrainWritesTheRunFolderAndNeverOverwritesARun) {
  const fs::path dir = temp_dir("train");
  const std::string args = "train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml run.total_steps=600 "
                           "run.eval_every_steps=200 run.name=tiny --no-plots run.output_dir=" + dir.string();
  const Output out = lnt(args);
  ASSERT_EQ(out.code, 0) << out.text;
  const fs::path run = dir / "tiny";
  for (const char* f : {"config.toml", "progress.csv", "summary.json", "checkpoints/forward.pt",
                        "checkpoints/reset.pt", "checkpoints/trainer.json"})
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

// The rows of progress.csv without the wall-clock column.
std::vector<std::string> rows_without_time(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

// Train `common` straight to `total` steps and, as "stopped", to `half`, then
// resume "stopped" to `total`; expect the same rows and counters. Returns the
// two summaries (straight, resumed).
std::pair<nlohmann::json, nlohmann::json> expect_resume_equals_straight(const fs::path& dir, const std::string& common,
                                                                         int total, int half) {
  const std::string budget = " run.total_steps=" + std::to_string(total);
  EXPECT_EQ(lnt(common + " run.name=straight" + budget).code, 0);
  EXPECT_EQ(lnt(common + " run.name=stopped run.total_steps=" + std::to_string(half)).code, 0);
  const Output resumed = lnt("train --resume " + (dir / "stopped").string() + budget + " --no-plots");
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_EQ(rows_without_time(dir / "stopped" / "progress.csv"), rows_without_time(dir / "straight" / "progress.csv"));
  std::ifstream a(dir / "straight" / "summary.json"), b(dir / "stopped" / "summary.json");
  const nlohmann::json sa = nlohmann::json::parse(a), sb = nlohmann::json::parse(b);
  EXPECT_EQ(sa["counters"], sb["counters"]);
  return {sa, sb};
}

// Stop a run, resume it with a larger budget: the same numbers as never stopping.
TEST(Cli, ResumedRunEqualsAnUninterruptedOne) {
  const fs::path dir = temp_dir("resume");
  const std::string common = "train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml run.eval_every_steps=300 "
                             "reset.learning_starts=100 forward.learning_starts=100 --no-plots --no-progress "
                             "run.output_dir=" + dir.string();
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

// Run lnt in the background, SIGTERM it once `started` exists (waiting at
// most 30 s), and append its exit code as "exit=N".
Output lnt_stopped_by_sigterm(const std::string& args, const fs::path& started) {
  return lnt(args + " & pid=$!; for i in $(seq 300); do [ -s " + started.string() +
             " ] && break; sleep 0.1; done; sleep 0.5; kill -TERM $pid; wait $pid; echo exit=$?");
}

TEST(Cli, ASignalStopsARunWithItsCheckpointAndSummaryAndItResumes) {
  const fs::path dir = temp_dir("signal");
  const fs::path run = dir / "long";
  // far more steps than it can take: SIGTERM once its progress.csv exists
  const Output out = lnt_stopped_by_sigterm("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml "
                                            "run.total_steps=100000000 run.name=long --no-plots --no-progress "
                                            "run.output_dir=" + dir.string() + " 2>&1",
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
  const Output resumed = lnt("train --resume " + run.string() + " --no-plots --no-progress run.total_steps=" +
                             std::to_string(steps + 50));
  EXPECT_EQ(resumed.code, 0) << resumed.text;
  std::ifstream again(run / "summary.json");
  const nlohmann::json done = nlohmann::json::parse(again);
  EXPECT_EQ(done["status"], "completed");
  EXPECT_GE(done["counters"]["env_steps"].get<int64_t>(), steps + 50);
  fs::remove_all(dir);
}

// The same on a MuJoCo task: the simulator's state is checkpointed exactly;
// then lnt render draws the run's policies and a task's initial state.
TEST(Cli, MujocoRunResumesBitForBitAndRenders) {
  const fs::path dir = temp_dir("mujoco");
  const std::string common = "train " LNT_SOURCE_DIR "/configs/cliff-cheetah-lnt.toml env.horizon=100 "
                             "run.eval_every_steps=600 run.eval_episodes=1 forward.learning_starts=300 "
                             "reset.learning_starts=300 forward.hidden=[32,32] reset.hidden=[32,32] "
                             "forward.batch_size=32 reset.batch_size=32 reset.ensemble_size=2 --no-plots --no-progress "
                             "run.output_dir=" + dir.string();
  const auto [sa, sb] = expect_resume_equals_straight(dir, common, 1200, 600);
  EXPECT_EQ(sa["counters"]["simulation_failures"], 0);

  const Output video = lnt("render " + (dir / "straight").string() + " --steps 15 --width 160 --height 120 --out " +
                           (dir / "rollout.mp4").string());
  ASSERT_EQ(video.code, 0) << video.text;
  EXPECT_GT(fs::file_size(dir / "rollout.mp4"), 1000u);
  const Output strip = lnt("render " + (dir / "straight").string() + " --steps 15 --frames 3 --width 160 "
                           "--height 120 --out " + (dir / "strip.png").string());
  ASSERT_EQ(strip.code, 0) << strip.text;
  EXPECT_GT(fs::file_size(dir / "strip.png"), 1000u);
  const Output task = lnt("render --env pusher --width 160 --height 120 --out " + (dir / "pusher.png").string());
  ASSERT_EQ(task.code, 0) << task.text;
  EXPECT_TRUE(fs::exists(dir / "pusher.png"));

  const Output grid = lnt("render --env gridworld-4x4 --out " + (dir / "grid.png").string());
  EXPECT_EQ(grid.code, 2);
  EXPECT_NE(grid.text.find("nothing to draw"), std::string::npos) << grid.text;
  const Output gif = lnt("render --env pusher --out " + (dir / "x.gif").string());
  EXPECT_EQ(gif.code, 2);
  EXPECT_NE(gif.text.find("must end in .mp4"), std::string::npos) << gif.text;
  EXPECT_EQ(lnt("render " + (dir / "nothing").string() + " --out " + (dir / "y.mp4").string()).code, 2);
  fs::remove_all(dir);
}

TEST(Cli, SweepComparesEachConfigWithTheStatusQuoOfTheSameTask) {
  const fs::path dir = temp_dir("sweep");
  const fs::path out = dir / "2024-06-01";  // would be a TOML date if passed unquoted
  const Output sweep = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-status_quo.toml --seeds 2 --jobs 2 --set run.total_steps=300 "
                           "--out " + out.string());
  ASSERT_EQ(sweep.code, 0) << sweep.text;
  std::ifstream in(out / "sweep.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["runs"].size(), 4u);
  const auto& lnt_group = report["groups"]["gridworld4x4-lnt"];
  const auto& sq_group = report["groups"]["gridworld4x4-status_quo"];
  EXPECT_EQ(lnt_group["runs"], 2);
  EXPECT_DOUBLE_EQ(sq_group["hard_resets_per_episode_mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(sq_group["hard_resets_vs_status_quo"].get<double>(), 0.0);
  EXPECT_NEAR(lnt_group["hard_resets_vs_status_quo"].get<double>(),
              lnt_group["hard_resets_mean"].get<double>() / sq_group["hard_resets_mean"].get<double>() - 1.0, 1e-9);
  EXPECT_TRUE(fs::exists(out / "table.txt"));
  EXPECT_TRUE(fs::exists(out / "gridworld4x4-lnt-seed1" / "summary.json"));

  // the status quo of another map is no reference
  const Output other = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld8x8-status_quo.toml --seeds 1 --set run.total_steps=200 --out " +
                           (dir / "other").string());
  ASSERT_EQ(other.code, 0) << other.text;
  std::ifstream in2(dir / "other" / "sweep.json");
  const nlohmann::json other_report = nlohmann::json::parse(in2);
  EXPECT_TRUE(other_report["groups"]["gridworld4x4-lnt"]["hard_resets_vs_status_quo"].is_null());
  EXPECT_FALSE(other_report["groups"]["gridworld8x8-status_quo"]["hard_resets_vs_status_quo"].is_null());

  const Output twice = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-lnt.toml --out " + (dir / "twice").string());
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.text.find("two configs are named 'gridworld4x4-lnt'"), std::string::npos) << twice.text;
  fs::remove_all(dir);
}

TEST(Cli, ASignalStopsASweepAndEachRunItStarted) {
  const fs::path dir = temp_dir("sweep_signal");
  const fs::path out = dir / "sweep";
  // three long runs, one at a time: SIGTERM to the sweep alone once the first is going
  const Output sweep = lnt_stopped_by_sigterm("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --seeds 3 "
                                              "--jobs 1 --set run.total_steps=100000000 --out " + out.string() +
                                              " > " + (dir / "sweep.txt").string() + " 2>&1",
                                              out / "gridworld4x4-lnt-seed0" / "progress.csv");
  EXPECT_NE(sweep.text.find("exit=143"), std::string::npos) << sweep.text;
  std::ifstream log(dir / "sweep.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("stopped by signal 15"), std::string::npos) << text;
  EXPECT_NE(text.find("gridworld4x4-lnt-seed0 stopped (exit 143)"), std::string::npos) << text;
  std::ifstream in(out / "gridworld4x4-lnt-seed0" / "summary.json");
  ASSERT_TRUE(in) << text;
  EXPECT_EQ(nlohmann::json::parse(in)["status"], "interrupted");
  EXPECT_TRUE(fs::exists(out / "gridworld4x4-lnt-seed0" / "checkpoints" / "trainer.json"));
  EXPECT_FALSE(fs::exists(out / "gridworld4x4-lnt-seed1"));  // never started
  fs::remove_all(dir);
}

// The two agents updating on two threads give the numbers of one thread.
TEST(Cli, ParallelUpdatesEqualSequentialOnes) {
  const fs::path dir = temp_dir("parallel");
  const std::string common = "train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml run.total_steps=1500 "
                             "reset.learning_starts=100 forward.learning_starts=100 --no-plots --no-progress "
                             "run.output_dir=" + dir.string();
  ASSERT_EQ(lnt(common + " run.name=two lnt.parallel_updates=true").code, 0);
  ASSERT_EQ(lnt(common + " run.name=one lnt.parallel_updates=false").code, 0);
  EXPECT_EQ(rows_without_time(dir / "two" / "progress.csv"), rows_without_time(dir / "one" / "progress.csv"));
  fs::remove_all(dir);
}

// Learning test, tiny budget: on the 4x4 gridworld LNT learns to reach the
// goal, resets without a person most of the time, and aborts next to holes.
TEST(Learning, LeaveNoTraceOnTheFourByFourGridworld) {
  const fs::path dir = temp_dir("learn");
  const Output out = lnt("train " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml run.total_steps=20000 "
                         "run.seed=1 run.name=learn lnt.parallel_updates=false --no-plots --no-progress "
                         "run.output_dir=" + dir.string());
  ASSERT_EQ(out.code, 0) << out.text;
  std::ifstream in(dir / "learn" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const auto& c = s["counters"];
  EXPECT_EQ(s["final_eval"]["success_rate"].get<double>(), 1.0);
  // status quo would need one hard reset per 30-step episode: 667 in 20000 steps
  EXPECT_LT(c["hard_resets"].get<double>(), 0.5 * 20000 / 30);
  EXPECT_GT(c["reset_successes"].get<int64_t>(), c["hard_resets"].get<int64_t>());
  EXPECT_GT(c["early_aborts"].get<int64_t>(), 0);
  EXPECT_GT(s["grid"]["fraction_aborts_next_to_absorbing"].get<double>(), 0.6);
  fs::remove_all(dir);
}

struct PendulumCase {
  std::string algo;
  int steps;  // TD3's delayed actor needs a little longer
};

void PrintTo(const PendulumCase& c, std::ostream* os) { *os << c.algo << ", " << c.steps << " steps"; }

class PendulumLearning : public ::testing::TestWithParam<PendulumCase> {};

// Learning test, reduced budget: SAC and TD3 swing the pendulum up. (The full
// check, 15,000 steps and a bar of -200 over 3 seeds, is a run reported in the
// README.) Fixed seed and one thread: the same numbers at every run.
TEST_P(PendulumLearning, SwingsUpWithinAReducedBudget) {
  const PendulumCase c = GetParam();
  const fs::path dir = temp_dir("pendulum_" + c.algo);
  const Output out = lnt("train " LNT_SOURCE_DIR "/configs/pendulum-" + c.algo + ".toml run.total_steps=" +
                         std::to_string(c.steps) + " run.eval_every_steps=0 run.name=p --no-plots --no-progress "
                         "run.output_dir=" + dir.string());
  ASSERT_EQ(out.code, 0) << out.text;
  std::ifstream in(dir / "p" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["final_eval"]["episodes"], 10);
  EXPECT_GT(s["final_eval"]["mean_return"].get<double>(), -300.0) << s["final_eval"];
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, PendulumLearning,
                         ::testing::Values(PendulumCase{"sac", 6000}, PendulumCase{"td3", 8000}),
                         [](const auto& info) { return info.param.algo; });

}  // namespace
}  // namespace lnt
