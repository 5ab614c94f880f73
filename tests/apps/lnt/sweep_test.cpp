// `lnt sweep`: the comparison with the status quo, its intervals, `lnt compare`, and signals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

TEST(Cli, SweepComparesEachConfigWithTheStatusQuoOfTheSameTask) {
  const fs::path dir = temp_dir("sweep");
  const fs::path out = dir / "2024-06-01";  // would be a TOML date if passed unquoted
  const Output sweep = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-status_quo.toml --seeds 2 --jobs 2 --set run.total_steps=300 "
                           "--out " +
                           out.string());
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

  // the headline per forward episode and per forward step too, and whether LNT ever aborted
  EXPECT_NEAR(
      lnt_group["hard_resets_per_episode_vs_status_quo"].get<double>(),
      lnt_group["hard_resets_per_episode_mean"].get<double>() / sq_group["hard_resets_per_episode_mean"].get<double>() -
          1.0,
      1e-9);
  EXPECT_NEAR(lnt_group["hard_resets_per_forward_step_vs_status_quo"].get<double>(),
              (lnt_group["hard_resets_mean"].get<double>() / lnt_group["forward_steps_mean"].get<double>()) /
                      (sq_group["hard_resets_mean"].get<double>() / sq_group["forward_steps_mean"].get<double>()) -
                  1.0,
              1e-9);
  const bool never_aborted = lnt_group["early_aborts_mean"].get<double>() == 0.0;
  EXPECT_EQ(lnt_group["never_aborted"].get<bool>(), never_aborted);
  EXPECT_FALSE(sq_group["never_aborted"].get<bool>());
  EXPECT_EQ(sweep.text.find("* never aborted") != std::string::npos, never_aborted) << sweep.text;

  // intervals: each bound around its estimate; P(improvement) on the status quo but not of it
  EXPECT_NE(sweep.text.find("95% bootstrap intervals over seeds"), std::string::npos) << sweep.text;
  for (const auto& cell : report["cells"])
    for (const auto& [name, m] : cell["metrics"].items()) {
      if (m.is_null()) continue;
      EXPECT_LE(m["mean_ci"]["low"].get<double>(), m["mean"].get<double>()) << name;
      EXPECT_GE(m["mean_ci"]["high"].get<double>(), m["mean"].get<double>()) << name;
      EXPECT_LE(m["iqm"]["low"].get<double>(), m["iqm"]["value"].get<double>()) << name;
      EXPECT_GE(m["iqm"]["high"].get<double>(), m["iqm"]["value"].get<double>()) << name;
    }
  const auto& lnt_cell = report["cells"][0];
  ASSERT_EQ(lnt_cell["cell"], "gridworld4x4-lnt");
  EXPECT_EQ(lnt_cell["metrics"]["hard_resets"]["better"], "lower");
  EXPECT_FALSE(lnt_cell["metrics"]["hard_resets"]["p_vs_status_quo"].is_null());
  EXPECT_TRUE(lnt_cell["metrics"]["early_aborts"]["p_vs_status_quo"].is_null());  // neither better high nor low
  EXPECT_TRUE(report["cells"][1]["metrics"]["hard_resets"]["p_vs_status_quo"].is_null());
  // two seeds: every interval carries the mark of fewer than 3 seeds
  EXPECT_TRUE(lnt_cell["metrics"]["hard_resets"]["few_seeds"].get<bool>());
  EXPECT_NE(sweep.text.find("! fewer than 3 seeds: the interval says little"), std::string::npos) << sweep.text;
  for (const char* companion : {"eval_success_last_k", "eval_success_auc", "eval_return_last_k", "eval_return_auc"})
    EXPECT_FALSE(lnt_cell["metrics"][companion].is_null()) << companion;
  // doing nothing beside each cell: idle's return (30 steps of -1), and whether the
  // lower end of the last-K deployed return's interval is above it
  const size_t start = sweep.text.find("config");
  const std::string header = sweep.text.substr(start, sweep.text.find('\n', start) - start);
  EXPECT_NE(header.find("idle return"), std::string::npos) << sweep.text;
  EXPECT_EQ(header.substr(header.size() - 7), "learned") << sweep.text;
  for (const auto& cell : report["cells"]) {
    EXPECT_EQ(cell["idle_return"].get<double>(), -30.0) << cell["cell"];
    const double low = cell["metrics"]["eval_return_last_k"]["mean_ci"]["low"].get<double>();
    EXPECT_EQ(cell["beats_idle"].get<bool>(), low > -30.0) << cell["cell"];
    const auto& steps = cell["metrics"];
    EXPECT_EQ(steps["forward_steps"]["mean"].get<double>() + steps["reset_steps"]["mean"].get<double>(), 300.0);
  }
  EXPECT_NE(report["cells"][1]["metrics"]["first_step_vetoes"]["mean"], nullptr);

  // folders written before the last-K figures and idle_eval: --collect recomputes
  // them (idle_eval from the task of config.toml), the same table digit for digit
  const std::string table = read_file(out / "table.txt");
  for (const char* run : {"gridworld4x4-lnt-seed0", "gridworld4x4-lnt-seed1", "gridworld4x4-status_quo-seed0",
                          "gridworld4x4-status_quo-seed1"}) {
    nlohmann::json summary = nlohmann::json::parse(read_file(out / run / "summary.json"));
    ASSERT_TRUE(summary.contains("eval_trend"));
    ASSERT_TRUE(summary.contains("idle_eval"));
    summary.erase("eval_trend");
    summary.erase("idle_eval");
    std::ofstream(out / run / "summary.json") << summary.dump(2);
  }
  const Output collected = lnt("sweep --collect " + out.string());
  ASSERT_EQ(collected.code, 0) << collected.text;
  EXPECT_EQ(read_file(out / "table.txt"), table);

  // lnt compare: a sweep cell against another, its P(improvement) that of the sweep's table
  const Output compare = lnt("compare " + (out / "gridworld4x4-lnt").string() + " " +
                             (out / "gridworld4x4-status_quo").string() + " --json " + (dir / "compare.json").string());
  ASSERT_EQ(compare.code, 0) << compare.text;
  EXPECT_NE(
      compare.text.find("A: " + (out / "gridworld4x4-lnt").string() + ": 2 runs of gridworld-4x4 (T 30, 300 steps)"),
      std::string::npos)
      << compare.text;
  const nlohmann::json compared = nlohmann::json::parse(read_file(dir / "compare.json"));
  EXPECT_DOUBLE_EQ(compared["metrics"]["hard_resets"]["p_a_better"]["value"].get<double>(),
                   lnt_cell["metrics"]["hard_resets"]["p_vs_status_quo"]["value"].get<double>());
  EXPECT_EQ(compared["metrics"]["hard_resets"]["a"]["runs"], 2);
  EXPECT_EQ(compared["a"]["idle_return"].get<double>(), -30.0);
  EXPECT_EQ(compared["a"]["beats_idle"], lnt_cell["beats_idle"]);
  EXPECT_NE(compare.text.find("A: idle return -30.0; the deployed return (last K) "), std::string::npos)
      << compare.text;
  EXPECT_DOUBLE_EQ(compared["metrics"]["hard_resets"]["a"]["mean"].get<double>(),
                   lnt_group["hard_resets_mean"].get<double>());
  const Output again =
      lnt("compare " + (out / "gridworld4x4-lnt").string() + " " + (out / "gridworld4x4-status_quo").string());
  EXPECT_EQ(again.text, compare.text);  // seeded: the same intervals
  const Output one_run =
      lnt("compare " + (out / "gridworld4x4-lnt-seed0").string() + " " + out.string() + " --metric hard_resets");
  ASSERT_EQ(one_run.code, 0) << one_run.text;
  EXPECT_NE(one_run.text.find("1 run of"), std::string::npos) << one_run.text;
  EXPECT_NE(one_run.text.find("4 runs of"), std::string::npos) << one_run.text;
  // one seed on a side: its interval is marked, as the sweep's table marks it
  EXPECT_NE(one_run.text.find(" !"), std::string::npos) << one_run.text;
  EXPECT_NE(one_run.text.find("! fewer than 3 seeds: the interval says little"), std::string::npos) << one_run.text;
  const Output missing = lnt("compare " + (out / "nothing").string() + " " + out.string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.text.find("nor a sweep's runs"), std::string::npos) << missing.text;
  const Output unknown = lnt("compare " + out.string() + " " + out.string() + " --metric resets");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.text.find("unknown metric 'resets'"), std::string::npos) << unknown.text;

  // the status quo of another map is no reference
  const Output other = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld8x8-status_quo.toml --seeds 1 --set run.total_steps=200 --out " +
                           (dir / "other").string());
  ASSERT_EQ(other.code, 0) << other.text;
  std::ifstream in2(dir / "other" / "sweep.json");
  const nlohmann::json other_report = nlohmann::json::parse(in2);
  EXPECT_TRUE(other_report["groups"]["gridworld4x4-lnt"]["hard_resets_vs_status_quo"].is_null());
  EXPECT_FALSE(other_report["groups"]["gridworld8x8-status_quo"]["hard_resets_vs_status_quo"].is_null());
  // a sweep of other configs into that folder is refused: its plan and table stay
  const std::string other_table = read_file(dir / "other" / "table.txt");
  const Output into_other = lnt("sweep " LNT_SOURCE_DIR
                                "/configs/gridworld8x8-status_quo.toml --seeds 1 "
                                "--set run.total_steps=200 --out " +
                                (dir / "other").string());
  EXPECT_EQ(into_other.code, 2) << into_other.text;
  EXPECT_NE(into_other.text.find("holds another sweep (2 runs; this one does not plan its run gridworld4x4-lnt-seed0)"),
            std::string::npos)
      << into_other.text;
  EXPECT_EQ(read_file(dir / "other" / "table.txt"), other_table);
  const Output status = lnt("sweep --status " + (dir / "other").string());
  EXPECT_NE(status.text.find("2 runs: 2 finished"), std::string::npos) << status.text;

  const Output twice = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-lnt.toml --out " +
                           (dir / "twice").string());
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.text.find("two configs are named 'gridworld4x4-lnt'"), std::string::npos) << twice.text;
  fs::remove_all(dir);
}

// Every line of `table` is a whole line of `output`, and every "wrote ..." line of the plot
// script begins a line: nothing another process printed landed inside a row.
void expect_rows_whole(const std::string& output, const std::string& table) {
  std::istringstream rows(table);
  int checked = 0;
  for (std::string row; std::getline(rows, row); ++checked)
    EXPECT_NE(("\n" + output).find("\n" + row + "\n"), std::string::npos) << "row broken in the output: " << row;
  EXPECT_GT(checked, 3);
  // and the plot script's lines come after the table, as they were made
  const size_t first_row = output.find(table.substr(0, table.find('\n')));
  EXPECT_LT(first_row, output.find("wrote ")) << output;
  for (size_t at = output.find("wrote "); at != std::string::npos; at = output.find("wrote ", at + 1))
    EXPECT_TRUE(at == 0 || output[at - 1] == '\n') << output.substr(at > 60 ? at - 60 : 0, 120);
}

// In a file (as in CI, `| tee`, the README demo's log), the tables of a sweep and of the
// demo come out whole, the plot script's lines after them, not inside their rows.
TEST(Cli, TheTablesOfASweepAndOfTheDemoStayWholeInAFile) {
  const fs::path dir = temp_dir("sweep_file");
  const Output sweep = lnt("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR
                           "/configs/gridworld4x4-status_quo.toml --seeds 2 --jobs 2 --set run.total_steps=600 "
                           "--out " +
                           (dir / "sweep").string() + " > " + (dir / "sweep.log").string() + " 2>&1");
  ASSERT_EQ(sweep.code, 0) << read_file(dir / "sweep.log");
  expect_rows_whole(read_file(dir / "sweep.log"), read_file(dir / "sweep" / "table.txt"));
  // the figure names of every sweep, a grid's (experiment_test.cpp) as a plain one's (paper_axes.png
  // needs deployed evaluations, which 600 steps do not reach)
  for (const char* figure : {"metrics.png", "curves.png"})
    EXPECT_TRUE(fs::exists(dir / "sweep" / "plots" / figure)) << figure;
  const Output demo = lnt("demo --seeds 1 --set run.total_steps=600 --out " + (dir / "demo").string() + " > " +
                          (dir / "demo.log").string() + " 2>&1");
  ASSERT_EQ(demo.code, 0) << read_file(dir / "demo.log");
  expect_rows_whole(read_file(dir / "demo.log"), read_file(dir / "demo" / "table.txt"));
  fs::remove_all(dir);
}

TEST(Cli, EachSetTakesOneValueSoAConfigMayFollowIt) {
  const fs::path dir = temp_dir("sweep_set");
  const Output out = lnt("sweep --set run.total_steps=100 " LNT_SOURCE_DIR
                         "/configs/gridworld4x4-status_quo.toml "
                         "--set run.eval_episodes=1 --seeds 1 --jobs 1 --out " +
                         (dir / "out").string());
  ASSERT_EQ(out.code, 0) << out.text;
  EXPECT_NE(read_file(dir / "out" / "table.txt").find("gridworld4x4-status_quo       1 "), std::string::npos)
      << read_file(dir / "out" / "table.txt");
  EXPECT_NE(read_file(dir / "out" / "gridworld4x4-status_quo-seed0" / "config.toml").find("total_steps = 100\n"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(Cli, ASignalStopsASweepAndEachRunItStarted) {
  const fs::path dir = temp_dir("sweep_signal");
  const fs::path out = dir / "sweep";
  // three long runs, one at a time: SIGTERM to the sweep alone once the first is going
  const Output sweep = lnt_stopped_by_sigterm("sweep " LNT_SOURCE_DIR
                                              "/configs/gridworld4x4-lnt.toml --seeds 3 "
                                              "--jobs 1 --set run.total_steps=100000000 --out " +
                                                  out.string() + " > " + (dir / "sweep.txt").string() + " 2>&1",
                                              out / "gridworld4x4-lnt-seed0" / "progress.csv");
  EXPECT_NE(sweep.text.find("exit=143"), std::string::npos) << sweep.text;
  const std::string text = read_file(dir / "sweep.txt");
  EXPECT_NE(text.find("stopped by signal 15"), std::string::npos) << text;
  EXPECT_NE(text.find("[1/3] gridworld4x4-lnt-seed0 stopped (exit 143)"), std::string::npos) << text;
  // the sitting made one run of the three: the two never started do not count
  const std::string sittings = read_file(out / "sittings.csv");
  EXPECT_NE(sittings.find(",1,3\n"), std::string::npos) << sittings;
  std::ifstream in(out / "gridworld4x4-lnt-seed0" / "summary.json");
  ASSERT_TRUE(in) << text;
  EXPECT_EQ(nlohmann::json::parse(in)["status"], "interrupted");
  EXPECT_TRUE(fs::exists(out / "gridworld4x4-lnt-seed0" / "checkpoints" / "trainer.json"));
  EXPECT_FALSE(fs::exists(out / "gridworld4x4-lnt-seed1"));  // never started
  fs::remove_all(dir);
}

// Results kept as data: an archived sweep (no checkpoints, its experiment file and configs inside)
// rebuilds the same table with --collect after the sweep's own folder is gone.
TEST(Cli, AnArchivedSweepRebuildsItsTableWithoutItsRunFolders) {
  const fs::path dir = temp_dir("archive");
  const fs::path out = dir / "runs", kept = dir / "results" / "quick";
  const Output sweep =
      lnt("sweep " LNT_SOURCE_DIR "/experiments/gridworld-q-min.toml --tier quick --out " + out.string());
  ASSERT_EQ(sweep.code, 0) << sweep.text;
  const Output archive = lnt("sweep --archive " + out.string() + " --into " + kept.string());
  ASSERT_EQ(archive.code, 0) << archive.text;
  const std::string table = read_file(out / "table.txt");
  fs::remove_all(out);
  EXPECT_TRUE(fs::exists(kept / "inputs" / "experiments" / "gridworld-q-min.toml"));
  EXPECT_TRUE(fs::exists(kept / "inputs" / "configs" / "gridworld4x4-status_quo.toml"));
  for (const auto& entry : fs::recursive_directory_iterator(kept))
    EXPECT_NE(entry.path().filename(), "checkpoints") << entry.path();
  fs::remove(kept / "table.txt");
  const Output collect = lnt("sweep --collect " + kept.string());
  ASSERT_EQ(collect.code, 0) << collect.text;
  EXPECT_EQ(read_file(kept / "table.txt"), table);
  EXPECT_EQ(lnt("sweep --into " + kept.string()).code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
