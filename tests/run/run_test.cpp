// Learning tests with tiny budgets, end to end through the lnt binary: LNT
// on the 4x4 gridworld, SAC and TD3 on the pendulum.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

// Learning test, tiny budget: on the 4x4 gridworld LNT learns to reach the
// goal, resets without a person most of the time, and aborts next to holes.
TEST(Learning, LeaveNoTraceOnTheFourByFourGridworld) {
  const fs::path dir = temp_dir("learn");
  const Output out = lnt("train " LNT_SOURCE_DIR
                         "/configs/gridworld4x4-lnt.toml run.total_steps=20000 "
                         "run.seed=1 run.name=learn lnt.parallel_updates=false --no-plots --no-progress "
                         "run.output_dir=" +
                         dir.string());
  ASSERT_EQ(out.code, 0) << out.text;
  std::ifstream in(dir / "learn" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const auto& c = s["counters"];
  EXPECT_EQ(s["final_eval"]["success_rate"].get<double>(), 1.0);
  // status quo would need one hard reset per 30-step episode: 667 in 20000 steps
  EXPECT_LT(c["hard_resets"].get<double>(), 0.5 * 20000 / 30);
  EXPECT_GT(c["reset_successes"].get<int64_t>(), c["hard_resets"].get<int64_t>());
  EXPECT_GT(c["early_aborts"].get<int64_t>(), 0);
  EXPECT_GT(s["grid"]["fraction_aborts_next_to_absorbing"].get<double>(), 0.6);
  // beside it, doing nothing on the same evaluation episodes: 30 steps of -1, never at the goal
  EXPECT_EQ(s["idle_eval"]["mean_return"].get<double>(), -30.0);
  EXPECT_EQ(s["idle_eval"]["episodes"], s["final_eval"]["episodes"]);
  EXPECT_GT(s["final_eval"]["mean_return"].get<double>(), -30.0);
  EXPECT_EQ(c["forward_steps"].get<int64_t>() + c["reset_steps"].get<int64_t>(), c["env_steps"].get<int64_t>());
  EXPECT_GT(c["full_episodes"].get<int64_t>(), 0);
  fs::remove_all(dir);
}

struct PendulumCase {
  std::string algo;
  int steps;  // TD3's delayed actor needs a little longer
};

void PrintTo(const PendulumCase& c, std::ostream* os) { *os << c.algo << ", " << c.steps << " steps"; }

class PendulumLearning : public ::testing::TestWithParam<PendulumCase> {};

// Learning test, reduced budget: SAC and TD3 swing the pendulum up. (The full
// check, 15,000 steps and a bar of -200 over 3 seeds, is a run reported in the
// README.) Fixed seed and one thread: the same numbers at every run.
TEST_P(PendulumLearning, SwingsUpWithinAReducedBudget) {
  const PendulumCase c = GetParam();
  const fs::path dir = temp_dir("pendulum_" + c.algo);
  const Output out =
      lnt("train " LNT_SOURCE_DIR "/configs/pendulum-" + c.algo + ".toml run.total_steps=" + std::to_string(c.steps) +
          " run.eval_every_steps=0 run.name=p --no-plots --no-progress "
          "run.output_dir=" +
          dir.string());
  ASSERT_EQ(out.code, 0) << out.text;
  std::ifstream in(dir / "p" / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["final_eval"]["episodes"], 10);
  EXPECT_GT(s["final_eval"]["mean_return"].get<double>(), -300.0) << s["final_eval"];
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Algorithms, PendulumLearning,
                         ::testing::Values(PendulumCase{"sac", 6000}, PendulumCase{"td3", 8000}),
                         [](const auto& info) { return info.param.algo; });

}  // namespace
}  // namespace lnt
