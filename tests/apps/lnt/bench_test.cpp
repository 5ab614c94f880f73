// `lnt bench`: its figures.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lnt/run/runtime.hpp"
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

// `--json -`: the same figures as JSON on stdout (the readable lines go to stderr), with the shapes.
TEST(Cli, BenchPrintsItsFiguresAsJson) {
  const Output out = shell(std::string("{ ") + LNT_BINARY +
                           " bench --seconds 0.1 --obs 3 --act 2 --hidden 8,8 --json - 2>/dev/null; }");
  ASSERT_EQ(out.code, 0) << out.text;
  const nlohmann::json report = nlohmann::json::parse(out.text, nullptr, false);
  ASSERT_FALSE(report.is_discarded()) << "stdout is not only JSON:\n" << out.text;
  EXPECT_EQ(report["observations"], 3);
  EXPECT_EQ(report["actions"], 2);
  EXPECT_EQ(report["hidden"], nlohmann::json::array({8, 8}));
  EXPECT_EQ(report["threads"], 1);
  // the BLAS and, for OpenBLAS, its kernels ("openblas, Haswell kernels")
  EXPECT_EQ(report["blas"].get<std::string>().rfind(blas_backend(), 0), 0u) << report["blas"];
  ASSERT_EQ(report["batches"].size(), 2u);
  for (const auto& row : report["batches"]) {
    EXPECT_GT(row["sac_updates_per_second"].get<double>(), 0.0);
    EXPECT_GT(row["td3_updates_per_second"].get<double>(), 0.0);
  }
}

// The training loop of a config, timed after its warm-up: its figures, in words and in JSON.
TEST(Cli, BenchLoopTimesAConfigsTrainingLoop) {
  const fs::path json = fs::temp_directory_path() / ("lnt_bench_loop_" + std::to_string(getpid()) + ".json");
  const Output out = lnt("bench --loop " LNT_SOURCE_DIR
                         "/configs/gridworld4x4-lnt.toml --seconds 0.5 "
                         "forward.learning_starts=50 reset.learning_starts=50 --json " +
                         json.string());
  ASSERT_EQ(out.code, 0) << out.text;
  for (const char* words : {"steps/s:", "FLOPs per env step:", "reached:", "idle, waiting for the other thread"})
    EXPECT_NE(out.text.find(words), std::string::npos) << words << "\n" << out.text;
  std::ifstream in(json);
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_GT(report["steps_per_second"].get<double>(), 0.0);
  EXPECT_GT(report["flops_per_step"].get<double>(), 0.0);
  EXPECT_EQ(report["threads"], 2);  // shared experience, parallel updates
  EXPECT_NEAR(report["forward_updates_per_step"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(report["failure_updates_per_step"].get<double>(), 0.0);  // [failure] is off
  EXPECT_EQ(report["flops_per_update"]["failure"].get<double>(), 0.0);
  fs::remove(json);
  EXPECT_EQ(lnt("bench --loop /nonexistent.toml").code, 2);
}

// With [failure] on, the failure critic's updates are part of the loop's work and of its FLOPs.
TEST(Cli, BenchLoopCountsTheFailureCritic) {
  const fs::path json = fs::temp_directory_path() / ("lnt_bench_failure_" + std::to_string(getpid()) + ".json");
  const Output off = lnt("bench --loop " LNT_SOURCE_DIR
                         "/configs/gridworld4x4-lnt.toml --seconds 0.3 "
                         "forward.learning_starts=50 reset.learning_starts=50");
  ASSERT_EQ(off.code, 0) << off.text;
  EXPECT_EQ(off.text.find("failure critic"), std::string::npos) << off.text;
  const Output on = lnt("bench --loop " LNT_SOURCE_DIR
                        "/configs/gridworld4x4-lnt.toml --seconds 0.3 "
                        "forward.learning_starts=50 reset.learning_starts=50 failure.enabled=true "
                        "failure.learning_starts=50 failure.hidden=[16,16] failure.batch_size=16 --json " +
                        json.string());
  ASSERT_EQ(on.code, 0) << on.text;
  for (const char* words : {"failure critic K=3", "failure critic update"})
    EXPECT_NE(on.text.find(words), std::string::npos) << words << "\n" << on.text;
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(json));
  // 4 passes of 3 heads over a batch of 16; a head is an MLP 20-16-16-1 (16 cells one-hot, 4 actions
  // one-hot): 2 (20*16 + 16*16 + 16) = 1,184 FLOPs per row
  const nlohmann::json& flops = r["flops_per_update"];
  EXPECT_EQ(flops["failure"].get<double>(), 4.0 * 3 * 16 * 1184);
  EXPECT_NEAR(r["failure_updates_per_step"].get<double>(), 1.0, 1e-9);  // train_every 1, past learning_starts
  const double expected = r["forward_updates_per_step"].get<double>() * flops["forward"].get<double>() +
                          r["reset_updates_per_step"].get<double>() * flops["reset"].get<double>() +
                          r["failure_updates_per_step"].get<double>() * flops["failure"].get<double>();
  EXPECT_NEAR(r["flops_per_step"].get<double>(), expected, 1e-6 * expected);
  EXPECT_GT(r["seconds"]["failure_update"].get<double>(), 0.0);
  fs::remove(json);
}

}  // namespace
}  // namespace lnt
