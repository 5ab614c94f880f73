// `lnt bench`: its figures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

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

// The training loop of a config, timed after its warm-up: its figures, in words and in JSON.
TEST(Cli, BenchLoopTimesAConfigsTrainingLoop) {
  const fs::path json = fs::temp_directory_path() / ("lnt_bench_loop_" + std::to_string(getpid()) + ".json");
  const Output out = lnt("bench --loop " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --seconds 0.5 "
                         "forward.learning_starts=50 reset.learning_starts=50 --json " + json.string());
  ASSERT_EQ(out.code, 0) << out.text;
  for (const char* words : {"steps/s:", "FLOPs per env step:", "reached:", "idle, waiting for the other thread"})
    EXPECT_NE(out.text.find(words), std::string::npos) << words << "\n" << out.text;
  std::ifstream in(json);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_GT(report["steps_per_second"].get<double>(), 0.0);
  EXPECT_GT(report["flops_per_step"].get<double>(), 0.0);
  EXPECT_EQ(report["threads"], 2);  // shared experience, parallel updates
  EXPECT_NEAR(report["forward_updates_per_step"].get<double>(), 1.0, 1e-9);
  fs::remove(json);
  EXPECT_EQ(lnt("bench --loop /nonexistent.toml").code, 2);
}

}  // namespace
}  // namespace lnt
