// `lnt sweep`: the comparison with the status quo, and signals.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  const std::string text = read_file(dir / "sweep.txt");
  EXPECT_NE(text.find("stopped by signal 15"), std::string::npos) << text;
  EXPECT_NE(text.find("gridworld4x4-lnt-seed0 stopped (exit 143)"), std::string::npos) << text;
  std::ifstream in(out / "gridworld4x4-lnt-seed0" / "summary.json");
  ASSERT_TRUE(in) << text;
  EXPECT_EQ(nlohmann::json::parse(in)["status"], "interrupted");
  EXPECT_TRUE(fs::exists(out / "gridworld4x4-lnt-seed0" / "checkpoints" / "trainer.json"));
  EXPECT_FALSE(fs::exists(out / "gridworld4x4-lnt-seed1"));  // never started
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
