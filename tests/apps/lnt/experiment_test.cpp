// `lnt sweep experiments/NAME.toml`: every experiment's quick tier end to
// end (grid, runs, table, figures), a sweep killed mid-way that finishes with
// the same table, and malformed experiment files refused before any run.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <fcntl.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

extern char** environ;

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

nlohmann::json json_of(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<std::string> experiment_files() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(LNT_SOURCE_DIR "/experiments"))
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class QuickTier : public ::testing::TestWithParam<std::string> {};

TEST_P(QuickTier, RunsEveryCellAndWritesTheTableAndFigures) {
  const std::string name = GetParam();
  const fs::path dir = temp_dir("experiment_" + name);
  const fs::path file = fs::path(LNT_SOURCE_DIR) / "experiments" / (name + ".toml");
  const Output sweep = lnt("sweep " + file.string() + " --tier quick --jobs 2 --out " + (dir / "out").string());
  ASSERT_EQ(sweep.code, 0) << sweep.text;
  const nlohmann::json report = json_of(dir / "out" / "experiment.json");
  const nlohmann::json& e = report["experiment"];
  EXPECT_EQ(e["name"], name);
  EXPECT_EQ(e["tier"], "quick");
  EXPECT_EQ(e["seeds"], 1);
  // every cell of the grid has its one run, and each metric a value or null
  size_t cells = 1;
  for (const auto& axis : e["grid"]) cells *= axis["values"].size();
  ASSERT_FALSE(report["cells"].empty());
  size_t grid_cells = 0;
  std::set<std::string> configs;
  for (const auto& cell : report["cells"]) {
    EXPECT_EQ(cell["runs"].size(), 1u) << cell["cell"];
    for (const auto& metric : e["metrics"]) EXPECT_TRUE(cell["metrics"].contains(metric["name"])) << cell["cell"];
    if (cell["baseline"]) continue;
    ++grid_cells;
    configs.insert(cell["config"].get<std::string>());
  }
  EXPECT_EQ(grid_cells, configs.size() * cells);
  EXPECT_EQ(report["runs"].size(), report["cells"].size());
  EXPECT_EQ(csv_rows(dir / "out" / "experiment.csv"), static_cast<int64_t>(report["cells"].size()));
  EXPECT_NE(read_file(dir / "out" / "table.txt").find("hard resets"), std::string::npos);
  for (const char* figure : {"metrics.png", "curves.png"})
    EXPECT_GT(fs::file_size(dir / "out" / "plots" / figure), 10000u) << figure << "\n" << sweep.text;
  EXPECT_EQ(fs::exists(dir / "out" / "plots" / "trade_off.png"), !e["trade_off"].empty());

  // a second sitting finds everything done: no run is made again
  const std::string table = read_file(dir / "out" / "table.txt");
  const Output again = lnt("sweep " + file.string() + " --tier quick --out " + (dir / "out").string());
  ASSERT_EQ(again.code, 0) << again.text;
  EXPECT_NE(again.text.find(std::to_string(report["cells"].size()) + " finished before, 0 to resume"),
            std::string::npos)
      << again.text;
  EXPECT_EQ(read_file(dir / "out" / "table.txt"), table);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Experiments, QuickTier, ::testing::ValuesIn(experiment_files()), [](const auto& info) {
  std::string n = info.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

// A process's state letter and parent from /proc/PID/stat; nullopt once it is gone.
std::optional<std::pair<char, pid_t>> state_and_parent(const std::string& pid) {
  std::ifstream stat("/proc/" + pid + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return std::nullopt;
  std::istringstream rest(line.substr(line.rfind(')') + 2));  // after the command name
  char state = 0;
  pid_t ppid = 0;
  rest >> state >> ppid;
  return std::make_pair(state, ppid);
}

// The lnt train processes a sweep started (their parent is the sweep).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto process = state_and_parent(name);
    if (process && process->second == parent) out.push_back(std::stoi(name));
  }
  return out;
}

// Whether a process is gone or a zombie.
bool ended(pid_t pid) {
  const auto process = state_and_parent(std::to_string(pid));
  return !process || process->first == 'Z';
}

// A run folder with a checkpoint and no summary: a run that is going.
bool a_run_is_checkpointed_midway(const fs::path& out) {
  if (!fs::exists(out)) return false;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "checkpoints" / "trainer.json") && !fs::exists(entry.path() / "summary.json"))
      return true;
  return false;
}

bool a_run_is_finished(const fs::path& out) {
  if (!fs::exists(out)) return false;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "summary.json")) return true;
  return false;
}

TEST(Experiment, KilledSweepAndRunsFinishWithTheTableOfAnUninterruptedSweep) {
  const fs::path dir = temp_dir("experiment_kill");
  const std::string file = LNT_SOURCE_DIR "/experiments/gridworld-reset-attempts.toml";
  const std::string budget = " --tier quick --jobs 2 --set run.total_steps=6000 --set run.checkpoint_every_steps=1000";
  const Output straight = lnt("sweep " + file + budget + " --out " + (dir / "straight").string());
  ASSERT_EQ(straight.code, 0) << straight.text;

  // the same sweep, killed with SIGKILL, itself and its runs, once one run is
  // finished and another is checkpointed midway
  const fs::path out = dir / "killed";
  std::vector<std::string> argv{LNT_BINARY,
                                "sweep",
                                file,
                                "--tier",
                                "quick",
                                "--jobs",
                                "2",
                                "--set",
                                "run.total_steps=6000",
                                "--set",
                                "run.checkpoint_every_steps=1000",
                                "--out",
                                out.string()};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (dir / "killed.txt").c_str(), O_WRONLY | O_CREAT, 0644);
  pid_t sweep = -1;
  ASSERT_EQ(posix_spawn(&sweep, LNT_BINARY, &actions, nullptr, args.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!(a_run_is_finished(out) && a_run_is_checkpointed_midway(out)) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const std::vector<pid_t> runs = children_of(sweep);
  kill(sweep, SIGKILL);
  for (pid_t run : runs) kill(run, SIGKILL);
  int status = 0;
  waitpid(sweep, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the sweep ended before it was killed";
  ASSERT_FALSE(runs.empty());
  for (int i = 0; i < 200 && !std::all_of(runs.begin(), runs.end(), ended); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(fs::exists(out / "table.txt"));

  const Output resumed = lnt("sweep " + file + budget + " --out " + out.string());
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  // the second sitting kept the finished runs and resumed at least one from its checkpoint
  std::smatch counts;
  ASSERT_TRUE(std::regex_search(resumed.text, counts, std::regex("(\\d+) finished before, (\\d+) to resume")))
      << resumed.text;
  EXPECT_GE(std::stoi(counts[1]), 1) << resumed.text;
  EXPECT_GE(std::stoi(counts[2]), 1) << resumed.text;
  EXPECT_EQ(read_file(out / "table.txt"), read_file(dir / "straight" / "table.txt")) << resumed.text;
  EXPECT_EQ(read_file(out / "experiment.csv"), read_file(dir / "straight" / "experiment.csv"));
  fs::remove_all(dir);
}

TEST(Experiment, AKilledSweepStopsItsRunsCleanly) {
  // SIGKILL to the sweep alone: its runs get a SIGHUP ($LNT_PARENT_PID) and checkpoint
  const fs::path dir = temp_dir("experiment_orphans");
  const Output killed = lnt("sweep " LNT_SOURCE_DIR
                            "/configs/gridworld4x4-lnt.toml --seeds 1 --jobs 1 "
                            "--set run.total_steps=100000000 --out " +
                            (dir / "out").string() + " > /dev/null 2>&1 & pid=$!; for i in $(seq 300); do [ -s " +
                            (dir / "out" / "gridworld4x4-lnt-seed0" / "progress.csv").string() +
                            " ] && break; sleep 0.1; done; kill -KILL $pid; wait $pid; echo exit=$?");
  EXPECT_NE(killed.text.find("exit=137"), std::string::npos) << killed.text;
  const fs::path summary = dir / "out" / "gridworld4x4-lnt-seed0" / "summary.json";
  for (int i = 0; i < 300 && !fs::exists(summary); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(summary));
  EXPECT_EQ(json_of(summary)["status"], "interrupted");
  fs::remove_all(dir);
}

// A malformed experiment file: exit 2, one message naming the problem, no run started.
void expect_refused(const std::string& toml, const std::string& message, const std::string& options = "") {
  const fs::path dir = temp_dir("experiment_bad");
  const fs::path file = dir / "bad.toml";
  std::ofstream(file) << toml;
  fs::copy(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml", dir / "grid.toml");
  const Output out = lnt("sweep " + file.string() + " " + options + " --out " + (dir / "out").string());
  EXPECT_EQ(out.code, 2) << out.text;
  EXPECT_NE(out.text.find(message), std::string::npos) << out.text;
  EXPECT_FALSE(fs::exists(dir / "out")) << "a run started";
  fs::remove_all(dir);
}

const std::string kHead = "[experiment]\nconfigs = [\"grid.toml\"]\n";
const std::string kTier = "[tiers.quick]\nset = { \"run.total_steps\" = 100 }\n";

TEST(Experiment, MalformedFilesExitTwoBeforeAnyRun) {
  expect_refused(kHead + "[grid]\n\"lnt.reset_attemps\" = [1, 2]\n" + kTier, "lnt.reset_attemps: unknown key");
  expect_refused(kHead + "[grid]\n\"lnt.reset_attempts\" = []\n" + kTier, "'grid.lnt.reset_attempts' is an empty list");
  expect_refused(kHead + "[grid]\n\"lnt.reset_attempts\" = [\"many\"]\n" + kTier, "reset_attempts");
  expect_refused(kHead + "[grid]\n\"lnt.reset_attempts\" = 4\n" + kTier, "'grid.lnt.reset_attempts' must be an array");
  expect_refused(kHead + kTier, "unknown tier 'huge'; its tiers: quick", "--tier huge");
  expect_refused(kHead + "seed = 3\n" + kTier,
                 "bad.toml:3: experiment.seed: unknown key; allowed keys in [experiment]: baselines, configs");
  expect_refused(kHead + "metrics = [\"falls\"]\n" + kTier, "unknown metric 'falls'");
  expect_refused(kHead, "no [tiers]");
  expect_refused("[experiment]\nconfigs = [\"nowhere.toml\"]\n" + kTier, "nowhere.toml' does not exist");
  expect_refused(kHead + "[tiers.quick]\nseeds = \"two\"\n", "tiers.quick.seeds must be an integer, got a string");
  expect_refused(kHead + "[grid\n" + kTier, "malformed TOML");
}

TEST(Experiment, ATierNeedsAnExperimentFile) {
  const Output out = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --tier quick --out /nonexistent/x");
  EXPECT_EQ(out.code, 2);
  EXPECT_NE(out.text.find("--tier needs an experiment file"), std::string::npos) << out.text;
}

}  // namespace
}  // namespace lnt
