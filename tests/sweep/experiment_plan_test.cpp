// Experiment files and their expansion into runs: the grid in the file's
// order, names, tiers, seeds and baselines, and the errors of malformed files.
#include "lnt/sweep/experiment_plan.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

class ExperimentPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lnt_plan_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "configs");
    fs::copy(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml", dir_ / "configs" / "grid-lnt.toml");
    fs::copy(LNT_SOURCE_DIR "/configs/gridworld4x4-status_quo.toml", dir_ / "configs" / "grid-sq.toml");
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& text) {
    const fs::path file = dir_ / "e.toml";
    std::ofstream(file) << text;
    return file;
  }

  fs::path dir_;
};

const char* kExperiment = R"(
[experiment]
title = "N and rules"
configs = ["configs/grid-lnt.toml"]
baselines = ["configs/grid-sq.toml"]
seeds = 2
metrics = ["hard_resets", "eval_success"]
set = { "run.eval_every_steps" = 0 }

[grid]
"reset.ensemble_size" = [1, 3]
lnt.abort_rule = ["optimistic", "pessimistic"]

[tiers.quick]
seeds = 1
set = { "run.total_steps" = 100 }

[tiers.local]
[tiers.local.set.run]
total_steps = 500
)";

TEST_F(ExperimentPlan, ReadsTheFileWithTheGridInItsOrder) {
  const ExperimentSpec spec = load_experiment_spec(write(kExperiment));
  EXPECT_EQ(spec.name, "e");
  EXPECT_EQ(spec.title, "N and rules");
  ASSERT_EQ(spec.configs.size(), 1u);
  EXPECT_EQ(fs::path(spec.configs[0]), (dir_ / "configs" / "grid-lnt.toml").lexically_normal());
  ASSERT_EQ(spec.grid.size(), 2u);
  EXPECT_EQ(spec.grid[0].key, "reset.ensemble_size");  // the file's order, not alphabetical
  EXPECT_EQ(spec.grid[1].key, "lnt.abort_rule");
  EXPECT_EQ(spec.grid[1].values, (std::vector<std::string>{"\"optimistic\"", "\"pessimistic\""}));
  EXPECT_EQ(spec.grid[1].labels, (std::vector<std::string>{"optimistic", "pessimistic"}));
  EXPECT_EQ(spec.overrides, (std::vector<std::string>{"run.eval_every_steps=0"}));
  ASSERT_EQ(spec.tiers.size(), 2u);
  EXPECT_EQ(spec.tiers[0].name, "quick");
  EXPECT_EQ(spec.default_tier, "local");
  EXPECT_EQ(spec.find_tier("local")->overrides, (std::vector<std::string>{"run.total_steps=500"}));
  EXPECT_TRUE(is_experiment_file(dir_ / "e.toml"));
  EXPECT_FALSE(is_experiment_file(dir_ / "configs" / "grid-lnt.toml"));
}

TEST_F(ExperimentPlan, ExpandsConfigsTimesGridTimesSeedsThenBaselines) {
  const ExperimentSpec spec = load_experiment_spec(write(kExperiment));
  const std::vector<PlannedRun> runs =
      plan_runs(spec, spec.find_tier("local"), {"run.progress_every_seconds=5"}, "out");
  ASSERT_EQ(runs.size(), 2u * 2u * 2u + 2u);
  EXPECT_EQ(runs[0].name, "grid-lnt-ensemble_size=1-abort_rule=optimistic-seed0");
  EXPECT_EQ(runs[1].name, "grid-lnt-ensemble_size=1-abort_rule=optimistic-seed1");
  EXPECT_EQ(runs[2].name, "grid-lnt-ensemble_size=1-abort_rule=pessimistic-seed0");
  EXPECT_EQ(runs[4].cell, "grid-lnt ensemble_size=3 abort_rule=optimistic");
  EXPECT_EQ(runs[8].name, "grid-sq-seed0");
  EXPECT_TRUE(runs[8].baseline);
  EXPECT_TRUE(runs[8].grid.empty());
  // the file's overrides, the tier's, the caller's, the cell's, then seed and folder
  EXPECT_EQ(runs[3].overrides,
            (std::vector<std::string>{"run.eval_every_steps=0", "run.total_steps=500", "run.progress_every_seconds=5",
                                      "reset.ensemble_size=1", "lnt.abort_rule=\"pessimistic\"", "run.seed=1",
                                      "run.output_dir=\"out\"",
                                      "run.name=\"grid-lnt-ensemble_size=1-abort_rule=pessimistic-seed1\""}));
  EXPECT_EQ(plan_runs(spec, spec.find_tier("quick"), {}, "out").size(), 4u + 1u);  // the tier's one seed
}

TEST_F(ExperimentPlan, NumbersKeepTheirTypeAndPrintShortest) {
  const ExperimentSpec spec = load_experiment_spec(
      write("[experiment]\nconfigs = [\"configs/grid-lnt.toml\"]\n[grid]\n\"lnt.safety\" = [0.1, 0.3]\n"
            "\"lnt.q_min\" = [-30.0, -2.5e-3]\n\"forward.hidden\" = [[64, 64], [8]]\n[tiers.quick]\n"));
  EXPECT_EQ(spec.grid[0].values, (std::vector<std::string>{"0.1", "0.3"}));        // not 0.29999999999999999
  EXPECT_EQ(spec.grid[1].values, (std::vector<std::string>{"-30.0", "-0.0025"}));  // still floats
  EXPECT_EQ(spec.grid[1].labels, (std::vector<std::string>{"-30", "-0.0025"}));
  EXPECT_EQ(spec.grid[2].values, (std::vector<std::string>{"[64, 64]", "[8]"}));
  EXPECT_EQ(spec.grid[2].labels, (std::vector<std::string>{"64x64", "8"}));
  const std::vector<PlannedRun> runs = plan_runs(spec, nullptr, {}, "out");
  EXPECT_EQ(runs.front().name, "grid-lnt-safety=0.1-q_min=-30-hidden=64x64-seed0");
}

TEST_F(ExperimentPlan, ACommandLineGridAxisTakesBareWordsAsStrings) {
  const GridAxis axis = parse_grid_option("lnt.abort_rule=optimistic,realistic");
  EXPECT_EQ(axis.key, "lnt.abort_rule");
  EXPECT_EQ(axis.values, (std::vector<std::string>{"optimistic", "realistic"}));
  EXPECT_THROW(parse_grid_option("lnt.reset_attempts="), ConfigError);
  EXPECT_THROW(parse_grid_option("lnt.reset_attempts=1,,2"), ConfigError);
  EXPECT_THROW(parse_grid_option("lnt.reset_attempts=1,1"), ConfigError);
  EXPECT_THROW(parse_grid_option("1,2"), ConfigError);
}

TEST_F(ExperimentPlan, AValueTheConfigRefusesFailsThePlanNamingTheRun) {
  const ExperimentSpec spec = load_experiment_spec(write(std::string(kExperiment) + "\n"));
  ExperimentSpec bad = spec;
  bad.grid[0].values = {"0"};  // ensemble_size 0
  bad.grid[0].labels = {"0"};
  try {
    plan_runs(bad, nullptr, {}, "out");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("run grid-lnt-ensemble_size=0-abort_rule=optimistic-seed0"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("ensemble_size"), std::string::npos) << e.what();
  }
}

TEST_F(ExperimentPlan, MalformedFilesNameTheFileAndTheKey) {
  const auto message = [&](const std::string& text) {
    try {
      load_experiment_spec(write(text));
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "[experiment]\nconfigs = [\"configs/grid-lnt.toml\"]\n";
  const std::string tier = "[tiers.quick]\n";
  EXPECT_NE(message(head + "[grid]\n\"lnt.reset_attempts\" = []\n" + tier).find("empty list"), std::string::npos);
  EXPECT_NE(message(head + "[grid]\n\"lnt.reset_attempts\" = [1, 1]\n" + tier).find("lists 1 twice"),
            std::string::npos);
  EXPECT_NE(message(head + "[grid]\nreset_attempts = [1]\n" + tier).find("section.key"), std::string::npos);
  EXPECT_NE(message(head + "trade_off = [\"hard_resets\"]\n" + tier).find("two metrics"), std::string::npos);
  EXPECT_NE(message(head + "headline = [\"hard_resets\", \"bogus\"]\n" + tier).find("unknown metric 'bogus'"),
            std::string::npos);
  EXPECT_NE(message(head + "[tiers]\n").find("[tiers] is empty"), std::string::npos);
  EXPECT_NE(message(head + "[tiers.quick]\nseeds = 1001\n").find("between 0 and 1000"), std::string::npos);
  EXPECT_NE(message(head + "[tiers.quick]\nsteps = 5\n").find("tiers.quick.steps: unknown key"), std::string::npos);
  // an unknown key is named once with its file and line
  EXPECT_EQ(
      message(head + "seed = 3\n" + tier).rfind((dir_ / "e.toml").string() + ":3: experiment.seed: unknown key", 0), 0u)
      << message(head + "seed = 3\n" + tier);
  EXPECT_NE(message("[experiment]\n" + tier).find("at least one config"), std::string::npos);
  EXPECT_EQ(message(head + tier), "no error");
  // [slurm] and a tier's slurm table: their keys and values are checked too
  EXPECT_NE(message(head + "[slurm]\nqos = \"high\"\n" + tier).find("slurm.qos: unknown key"), std::string::npos);
  EXPECT_NE(message(head + "[slurm]\ntime = \"2h\"\n" + tier).find("slurm.time '2h'"), std::string::npos);
  EXPECT_NE(message(head + "[slurm]\ncpus_per_task = \"2\"\n" + tier).find("slurm.cpus_per_task must be an integer"),
            std::string::npos);
  EXPECT_NE(message(head + "[tiers.quick.slurm]\nmem = \"lots\"\n").find("tiers.quick.slurm.mem 'lots'"),
            std::string::npos);
}

TEST_F(ExperimentPlan, SlurmOptionsOfTheFileAndItsTierMerge) {
  const ExperimentSpec spec = load_experiment_spec(write(
      "[experiment]\nconfigs = [\"configs/grid-lnt.toml\"]\n"
      "[slurm]\npartition = \"cpu\"\ntime = \"0-04:00:00\"\nextra = [\"--qos=normal\"]\n"
      "[tiers.quick]\n[tiers.paper]\nslurm = { time = \"2-00:00:00\", mem = \"8G\", extra = [\"--nice=10\"] }\n"));
  SlurmOptions merged = spec.slurm;
  merged.merge(spec.find_tier("paper")->slurm);
  EXPECT_EQ(merged.partition, "cpu");
  EXPECT_EQ(merged.time, "2-00:00:00");
  EXPECT_EQ(merged.mem, "8G");
  EXPECT_EQ(merged.cpus(), 2);
  EXPECT_EQ(merged.extra, (std::vector<std::string>{"--qos=normal", "--nice=10"}));
  EXPECT_TRUE(spec.find_tier("quick")->slurm.time.empty());
}

}  // namespace
}  // namespace lnt
