// A program rebuilds an archived sweep's tables with the library alone: the
// same table.txt byte for byte, printed to the stream it gives and nowhere
// else; a run no longer finished keeps the table of every run and puts the
// finished runs' table in partial/.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lnt/sweep/sweep_collect.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;

// results/pendulum copied to a folder of this test's own.
fs::path copy_of_pendulum_results(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("lnt-collect-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::copy(fs::path(LNT_SOURCE_DIR) / "results" / "pendulum", out, fs::copy_options::recursive);
  fs::remove_all(out / "plots");  // the figures need the plot script: not this test's business
  return out;
}

TEST(SweepCollect, RebuildsTheTableOfAResultsFolderToTheStreamItIsGiven) {
  const fs::path out = copy_of_pendulum_results("whole");
  const std::string kept = read_file(out / "table.txt");
  fs::remove(out / "table.txt");
  fs::remove(out / "experiment.csv");
  std::ostringstream printed, errors;
  ::testing::internal::CaptureStdout();
  const CollectResult result = collect_sweep(out, printed, errors);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_TRUE(result.complete());
  EXPECT_TRUE(result.partial.empty());
  EXPECT_EQ(read_file(out / "table.txt"), kept);
  EXPECT_EQ(read_file(out / "experiment.csv"), read_file(fs::path(LNT_SOURCE_DIR) / "results/pendulum/experiment.csv"));
  EXPECT_NE(printed.str().find(kept), std::string::npos) << printed.str();
  EXPECT_EQ(errors.str(), "");
  for (const auto& entry : fs::directory_iterator(out))  // every file written whole: no staging file left
    EXPECT_EQ(entry.path().extension(), entry.path().extension() == ".tmp" ? ".none" : entry.path().extension());
  fs::remove_all(out);
}

TEST(SweepCollect, ARunNoLongerFinishedKeepsTheTableOfEveryRun) {
  const fs::path out = copy_of_pendulum_results("partial");
  const std::string kept = read_file(out / "table.txt");
  fs::remove(out / "pendulum-td3-seed2" / "summary.json");
  std::ostringstream printed, errors;
  const CollectResult result = collect_sweep(out, printed, errors);
  ASSERT_EQ(result.not_finished.size(), 1u);
  EXPECT_EQ(result.not_finished.front(), "pendulum-td3-seed2 (interrupted)");
  EXPECT_EQ(result.partial, out / "partial");
  EXPECT_EQ(read_file(out / "table.txt"), kept);
  EXPECT_TRUE(fs::exists(out / "partial" / "table.txt"));
  EXPECT_NE(read_file(out / "partial" / "table.txt"), kept);
  EXPECT_NE(errors.str().find("1 of 6 runs are not finished: pendulum-td3-seed2 (interrupted)"), std::string::npos)
      << errors.str();
  fs::remove_all(out);
}

}  // namespace
}  // namespace lnt
