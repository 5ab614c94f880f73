// How a sweep makes a planned run in this sitting from what its folder holds:
// fresh, started again, finished before, or refused for another config's run.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "lnt/core/error.hpp"
#include "lnt/sweep/run_job.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

const fs::path kFinishedPendulumRun = fs::path(LNT_SOURCE_DIR) / "results" / "pendulum" / "pendulum-sac-seed0";

TEST(RunJob, HowARunIsMadeFromItsFolder) {
  const fs::path out = fs::temp_directory_path() / ("lnt-run-job-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  PlannedRun run{.config = (kFinishedPendulumRun / "config.toml").string(), .name = "pendulum-sac-seed0"};
  RunJob fresh = plan_job(run, out, false);
  EXPECT_EQ(fresh.start, RunJob::Start::fresh);
  ASSERT_EQ(fresh.attempts.size(), 1u);
  EXPECT_EQ(train_arguments(fresh.attempts.front()), (std::vector<std::string>{"train", run.config}));

  fs::create_directories(out / run.name);  // stopped before it wrote its config
  EXPECT_EQ(plan_job(run, out, false).start, RunJob::Start::restart);
  EXPECT_EQ(train_arguments(plan_job(run, out, false).attempts.front()).back(), "--overwrite");

  for (const char* file : {"config.toml", "summary.json", "progress.csv"})
    fs::copy_file(kFinishedPendulumRun / file, out / run.name / file);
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
