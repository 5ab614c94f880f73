// A planned run's state from what its folder holds and what Slurm says of it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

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

}  // namespace
}  // namespace lnt
