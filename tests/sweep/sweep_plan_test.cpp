// A program plans a sweep with the library alone: a request of configs, seeds
// and a grid becomes its runs; the plan file read back gives the same runs; an
// out folder of another sweep is refused; one thread per run when cores are few.
#include "lnt/sweep/sweep_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> run_names(const Sweep& sweep) {
  std::vector<std::string> names;
  for (const PlannedRun& run : sweep.runs) names.push_back(run.name);
  return names;
}

class SweepPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("lnt-sweep-plan-" + std::to_string(::getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
    request_.configs = {LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml"};
    request_.seeds = 2;
    request_.grid = {"lnt.reset_attempts=1,2"};
    request_.out = out_;
  }
  void TearDown() override { fs::remove_all(out_); }

  fs::path out_;
  SweepRequest request_;
};

TEST_F(SweepPlan, ARequestBecomesItsRunsAndThePlanFileGivesThemBack) {
  Sweep sweep = describe_sweep(request_);
  EXPECT_FALSE(sweep.from_file);
  EXPECT_EQ(sweep.out, out_);
  plan_sweep(sweep, {"run.total_steps=500"});
  // by seed, then cell
  EXPECT_EQ(
      run_names(sweep),
      (std::vector<std::string>{"gridworld4x4-lnt-reset_attempts=1-seed0", "gridworld4x4-lnt-reset_attempts=2-seed0",
                                "gridworld4x4-lnt-reset_attempts=1-seed1", "gridworld4x4-lnt-reset_attempts=2-seed1"}));
  EXPECT_EQ(total_steps_of(sweep.runs.front()), 500);
  write_plan(sweep, request_, "local");
  std::string backend;
  const Sweep again = read_plan(out_, &backend);
  EXPECT_EQ(backend, "local");
  EXPECT_EQ(run_names(again), run_names(sweep));
  EXPECT_EQ(again.overrides, sweep.overrides);
  EXPECT_EQ(total_steps_of(again.runs.back()), 500);
}

TEST_F(SweepPlan, AnOutFolderOfAnotherSweepIsRefusedUnlessOverwritten) {
  Sweep sweep = describe_sweep(request_);
  plan_sweep(sweep, {});
  check_plan_folder(sweep, false);  // an empty folder takes any sweep
  write_plan(sweep, request_, "local");
  SweepRequest more = request_;  // more seeds of the same cells go on in it
  more.seeds = 3;
  Sweep bigger = describe_sweep(more);
  plan_sweep(bigger, {});
  EXPECT_NO_THROW(check_plan_folder(bigger, false));
  SweepRequest other = request_;
  other.grid = {"lnt.reset_attempts=4"};
  Sweep another = describe_sweep(other);
  plan_sweep(another, {});
  EXPECT_THROW(check_plan_folder(another, false), UserError);
  EXPECT_NO_THROW(check_plan_folder(another, true));
  std::ofstream(out_ / "sweep-plan.json") << "{";
  EXPECT_THROW(read_plan(out_), UserError);
  EXPECT_THROW(read_plan(out_ / "nowhere"), UserError);
}

TEST_F(SweepPlan, ATierNeedsAnExperimentFileAndAnExperimentFileItsTier) {
  SweepRequest tiered = request_;
  tiered.tier = "local";
  EXPECT_THROW(describe_sweep(tiered), UserError);
  SweepRequest experiment;
  experiment.configs = {LNT_SOURCE_DIR "/experiments/pendulum.toml"};
  experiment.tier = "no-such-tier";
  EXPECT_THROW(describe_sweep(experiment), ConfigError);
  experiment.tier = "";
  const Sweep sweep = describe_sweep(experiment);
  EXPECT_TRUE(sweep.from_file);
  ASSERT_TRUE(sweep.tier);
  EXPECT_EQ(sweep.out, fs::path("runs") / sweep.spec.name / sweep.tier->name);
}

TEST(SweepThreads, OneThreadPerRunWhenTheCoresAreFewerThanTwoPerRun) {
  EXPECT_EQ(thread_policy({"a.b=1"}, 1.0), (std::vector<std::string>{"a.b=1", "lnt.parallel_updates=false"}));
  EXPECT_EQ(thread_policy({"a.b=1"}, 2.0), (std::vector<std::string>{"a.b=1"}));
  EXPECT_EQ(thread_policy({"lnt.parallel_updates=true"}, 1.0), (std::vector<std::string>{"lnt.parallel_updates=true"}));
}

}  // namespace
}  // namespace lnt
