// The public names renamed before keep working, deprecated, for a release: a
// program written against lnt/experiment/experiment.hpp's run_experiment and
// resume_experiment (now lnt/run/run.hpp's train_run and resume_run) compiles
// and runs as it did.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#include "lnt/config/config_loader.hpp"
#include "lnt/experiment/experiment.hpp"
#include "lnt/experiment/run_summary.hpp"
#include "lnt/experiment/statistics.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

TEST(DeprecatedNames, RunExperimentAndResumeExperimentStillRun) {
  const std::filesystem::path dir = testing::temp_dir("deprecated_names");
  RunOptions options;
  options.progress = false;
  options.plots = false;
  std::ostringstream log;
  options.log = &log;
  const ExperimentConfig config = load_config(LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml",
                                              {"run.output_dir=" + dir.string(), "run.name=run", "run.total_steps=600",
                                               "run.check_env=false", "lnt.parallel_updates=false"});
  const RunResult first = run_experiment(config, options);
  ASSERT_TRUE(first.ok) << log.str();
  EXPECT_EQ(first.summary.status, RunStatus::completed);
  const RunResult resumed = resume_experiment(dir / "run", {"run.total_steps=900"}, options);
  ASSERT_TRUE(resumed.ok) << log.str();
  EXPECT_TRUE(resumed.summary.resumed);
  EXPECT_GE(resumed.summary.counters.env_steps, 900);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lnt
#pragma GCC diagnostic pop
