// A sweep's folder archived as a results/ folder: every finished run's compact
// files and the inputs it was planned from, no checkpoint, and a plan that
// names its inputs relative to it, so that its tables rebuild anywhere.
#include "lnt/sweep/sweep_archive.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "lnt/sweep/sweep_collect.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;

TEST(SweepArchive, KeepsTheCompactFilesAndRebuildsTheSameTable) {
  const fs::path scratch = fs::temp_directory_path() / ("lnt-archive-" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  const fs::path sweep = scratch / "sweep", dest = scratch / "kept";
  fs::copy(fs::path(LNT_SOURCE_DIR) / "results" / "pendulum", sweep, fs::copy_options::recursive);
  fs::create_directories(sweep / "pendulum-sac-seed0" / "checkpoints");  // a run folder's checkpoint stays behind
  std::ofstream(sweep / "pendulum-sac-seed0" / "checkpoints" / "trainer.json") << "{}";
  fs::remove(sweep / "pendulum-td3-seed2" / "summary.json");  // not finished: not archived

  EXPECT_EQ(archive_sweep(sweep, dest), 5);
  EXPECT_TRUE(fs::exists(dest / "pendulum-sac-seed0" / "summary.json"));
  EXPECT_FALSE(fs::exists(dest / "pendulum-sac-seed0" / "checkpoints"));
  EXPECT_FALSE(fs::exists(dest / "pendulum-td3-seed2"));
  std::ifstream plan_file(dest / "sweep-plan.json");
  const nlohmann::json plan = nlohmann::json::parse(plan_file);
  for (const auto& config : plan.at("configs")) {
    EXPECT_TRUE(fs::path(config.get<std::string>()).is_relative()) << config;
    EXPECT_TRUE(fs::exists(dest / config.get<std::string>())) << config;
  }
  for (const auto& entry : fs::recursive_directory_iterator(dest))
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();  // every copy whole

  // the five runs' table beside the six runs' one kept from the sweep
  std::ostringstream out, err;
  const CollectResult result = collect_sweep(dest, out, err);
  EXPECT_FALSE(result.complete());
  EXPECT_EQ(read_file(dest / "table.txt"), read_file(fs::path(LNT_SOURCE_DIR) / "results/pendulum/table.txt"));
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace lnt
