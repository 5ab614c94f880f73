// A planned run's state from what its folder holds and what Slurm says of it,
// and how a sweep makes the run in this sitting from the same folder.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lnt/core/error.hpp"
#include "lnt/sweep/run_job.hpp"
#include "lnt/sweep/run_state.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

const fs::path kFinishedRun = fs::path(LNT_SOURCE_DIR) / "results" / "pendulum" / "pendulum-sac-seed0";

fs::path scratch_folder(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("lnt-run-state-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  return out;
}

TEST(RunState, FromTheFolderAndTheQueue) {
  const fs::path out = scratch_folder("states");
  const fs::path run = out / "run";
  EXPECT_EQ(run_state(run, summary_in(run)), RunState::not_started);
  EXPECT_EQ(run_state(run, summary_in(run), "PENDING"), RunState::pending);
  EXPECT_EQ(run_state(run, summary_in(run), "RUNNING"), RunState::running);
  EXPECT_EQ(run_state(run, summary_in(run), "FAILED"), RunState::failed);  // ended without a checkpoint
  fs::create_directories(run);
  EXPECT_EQ(run_state(run, summary_in(run)), RunState::interrupted);
  std::ofstream(run / "summary.json") << "{\"status\": ";  // cut short
  EXPECT_FALSE(summary_in(run));
  EXPECT_EQ(run_state(run, summary_in(run)), RunState::damaged);
  fs::copy_file(kFinishedRun / "summary.json", run / "summary.json", fs::copy_options::overwrite_existing);
  ASSERT_TRUE(summary_in(run));
  EXPECT_EQ(run_state(run, summary_in(run)), RunState::finished);
  EXPECT_STREQ(to_string(RunState::not_started), "not started");
  fs::remove_all(out);
}

TEST(RunJob, HowARunIsMadeFromItsFolder) {
  const fs::path out = scratch_folder("jobs");
  PlannedRun run{.config = (kFinishedRun / "config.toml").string(), .name = "pendulum-sac-seed0"};
  RunJob fresh = plan_job(run, out, false);
  EXPECT_EQ(fresh.start, RunJob::Start::fresh);
  ASSERT_EQ(fresh.attempts.size(), 1u);
  EXPECT_EQ(train_arguments(fresh.attempts.front()), (std::vector<std::string>{"train", run.config}));

  fs::create_directories(out / run.name);  // stopped before it wrote its config
  EXPECT_EQ(plan_job(run, out, false).start, RunJob::Start::restart);
  EXPECT_EQ(train_arguments(plan_job(run, out, false).attempts.front()).back(), "--overwrite");

  for (const char* file : {"config.toml", "summary.json", "progress.csv"})
    fs::copy_file(kFinishedRun / file, out / run.name / file);
  EXPECT_EQ(plan_job(run, out, false).start, RunJob::Start::finished);
  EXPECT_EQ(plan_job(run, out, true).start, RunJob::Start::fresh);  // --overwrite: made again

  run.overrides = {"run.total_steps=1000"};  // the folder holds a run of another config
  try {
    plan_job(run, out, false);
    ADD_FAILURE() << "a folder of another config was taken";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("holds a run of another config"), std::string::npos) << e.what();
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace lnt
