// The run folder's files: progress.csv's schema and rows, refusing to
// overwrite a run, atomic writes, and summary.json as RunSummary.
#include "lnt/run/run_folder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "lnt/core/error.hpp"
#include "lnt/run/run_summary.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::temp_dir;

TEST(ProgressCsv, EveryColumnIsDocumentedAndWrittenInOrder) {
  const fs::path dir = temp_dir("run_folder_csv");
  fs::create_directories(dir);
  EpisodeRecord record;
  record.episode = 3;
  record.forward_steps = 4;
  record.reset_steps = 2;
  record.forward_return = -1.5;
  record.early_abort = true;
  record.forward_loss = 0.25;
  record.reset_loss = std::nan("");
  TrainerCounters counters;
  counters.env_steps = 10;
  counters.hard_resets = 1;
  counters.lifetime_forward_reward = -5.0;
  {
    ProgressCsv csv(dir / "progress.csv", false);
    csv.write(record, counters, EvalResult{2, 7.0, 0.5, 0.0}, 1.5);
    record.abort_to_fall_steps = 2;
    counters.aborts_by_failure_critic = 1;
    csv.write(record, counters, std::nullopt, 2.0);
  }
  std::string header;
  for (const ProgressColumn& c : progress_columns()) {
    EXPECT_GT(std::string(c.doc).size(), 10u) << c.name;
    header += (header.empty() ? "" : ",") + std::string(c.name);
  }
  EXPECT_EQ(read_file(dir / "progress.csv"), header + "\n" +
                                                 "3,10,4,2,-1.5,1,0,0,0,0,0,1,0,0,-0.5,7,0.5,0.25,,0,,1.5\n"
                                                 "3,10,4,2,-1.5,1,0,0,0,0,0,1,0,0,-0.5,,,0.25,,1,2,2\n");
  {
    ProgressCsv again(dir / "progress.csv", true);  // appending: no second header
  }
  EXPECT_EQ(read_file(dir / "progress.csv").find(header, 1), std::string::npos);
  fs::remove_all(dir);
}

// A run an older lnt began, resumed by this one, goes on with the columns it has.
TEST(ProgressCsv, AppendingToAnOlderFileKeepsItsColumns) {
  const fs::path dir = temp_dir("run_folder_old_csv");
  fs::create_directories(dir);
  std::string old_header;  // before the failure critic's columns
  for (const ProgressColumn& c : progress_columns()) {
    const std::string name = c.name;
    if (name != "aborts_by_failure_critic" && name != "abort_to_fall_steps")
      old_header += (old_header.empty() ? "" : ",") + name;
  }
  { std::ofstream(dir / "progress.csv") << old_header << "\n"; }
  EpisodeRecord record;
  record.episode = 1;
  TrainerCounters counters;
  {
    ProgressCsv csv(dir / "progress.csv", true);
    csv.write(record, counters, std::nullopt, 1.0);
  }
  EXPECT_EQ(read_file(dir / "progress.csv"), old_header + "\n1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,,,0,0,1\n");
  { std::ofstream(dir / "progress.csv") << "episode,something_else\n"; }
  EXPECT_THROW(ProgressCsv(dir / "progress.csv", true), UserError);
  fs::remove_all(dir);
}

TEST(RunFolder, ARunIsOverwrittenOnlyWhenAsked) {
  const fs::path root = temp_dir("run_folder_prepare"), dir = root / "run";
  prepare_run_folder(dir, false);
  EXPECT_TRUE(fs::is_directory(dir));
  write_file_atomically(dir / "summary.json", "{}\n");
  EXPECT_THROW(prepare_run_folder(dir, false), UserError);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));  // nothing written is lost
  prepare_run_folder(dir, true);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  fs::remove_all(root);
}

TEST(RunFolder, AtomicWritesLeaveNoTemporaryFile) {
  const fs::path dir = temp_dir("run_folder_atomic");
  fs::create_directories(dir);
  write_file_atomically(dir / "a.txt", "one");
  write_file_atomically(dir / "a.txt", "two");
  EXPECT_EQ(read_file(dir / "a.txt"), "two");
  EXPECT_FALSE(fs::exists(dir / "a.txt.tmp"));
  EXPECT_THROW(write_file_atomically(dir / "missing" / "b.txt", "x"), IoError);
  fs::remove_all(dir);
}

TEST(RunSummary, RoundTripsThroughSummaryJson) {
  const fs::path dir = temp_dir("run_folder_summary");
  fs::create_directories(dir);
  RunSummary s;
  s.status = RunStatus::interrupted;
  s.run = "r";
  s.env = "gridworld-4x4";
  s.mode = Mode::lnt;
  s.q_min = -21.0;
  s.counters.hard_resets = 7;
  s.counters.episodes = 14;
  s.final_eval = {5, -3.0, 0.8, 0.2};
  s.eval_trend = EvalTrend{5, 12, -4.0, 0.6, -7.5, 0.4};  // without one, read_run_summary computes it (eval_trend_test)
  s.grid = AbortMapSummary{1, 2, {"SH"}, {3, 0}, 3, 0, 1.0};
  s.idle_eval = EvalResult{5, -3.5, 0.0, 0.0};
  s.counters.first_step_vetoes = 2;
  s.counters.full_episodes = 3;
  write_file_atomically(dir / "summary.json", nlohmann::json(s).dump(2));
  const RunSummary back = read_run_summary(dir);
  EXPECT_EQ(nlohmann::json(back), nlohmann::json(s));
  ASSERT_TRUE(back.idle_eval.has_value());
  EXPECT_EQ(back.idle_eval->mean_return, -3.5);
  EXPECT_EQ(back.counters.full_episodes, 3);
  EXPECT_DOUBLE_EQ(back.hard_resets_per_episode(), 0.5);
  ASSERT_TRUE(back.grid.has_value());
  EXPECT_EQ(back.grid->aborts_by_cell, (std::vector<int64_t>{3, 0}));

  write_file_atomically(dir / "summary.json", "{\"status\": 1}");
  try {
    read_run_summary(dir);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("is not a summary lnt wrote"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_run_summary(dir / "nowhere"), UserError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
