// A program of its own makes a sweep's table from run folders with the library alone: the
// experiment file planned at its tier, the runs' folders read, the same table.txt and
// headline.md as `lnt sweep --collect` kept in results/, and the same numbers typed (SweepTable).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "lnt/sweep/sweep_report.hpp"
#include "lnt/sweep/sweep_table.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(SweepReport, AProgramMakesTheTableOfAResultsFolder) {
  const fs::path results = fs::path(LNT_SOURCE_DIR) / "results" / "pendulum";
  const fs::path out = fs::temp_directory_path() / ("lnt-sweep-report-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::copy(results, out, fs::copy_options::recursive);
  fs::remove(out / "table.txt");

  Sweep sweep;
  sweep.spec = load_experiment_spec(out / "inputs" / "experiments" / "pendulum.toml");
  sweep.tier = *sweep.spec.find_tier("local");
  sweep.from_file = true;
  sweep.out = out;
  sweep.runs = plan_runs(sweep.spec, &*sweep.tier, {}, out);
  ASSERT_EQ(sweep.runs.size(), 6u);
  std::ostringstream stream;  // the report prints to the stream it is given, and nowhere else
  ::testing::internal::CaptureStdout();
  const std::vector<std::string> missing = report_sweep(sweep, stream, {.figures = false});
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  const std::string printed = stream.str();
  EXPECT_TRUE(missing.empty());
  EXPECT_EQ(contents(out / "table.txt"), contents(results / "table.txt"));
  EXPECT_NE(printed.find(contents(results / "table.txt")), std::string::npos) << printed;

  // the same numbers, typed: the rows the table prints
  const SweepTable table = make_sweep_table(sweep);
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[0].cell(), "pendulum-sac");
  EXPECT_EQ(table.rows[0].runs.size(), 3u);
  EXPECT_EQ(table.rows[1].status_quo,
            &table.rows[0]);  // both run the status quo's protocol: the first is the reference
  const MetricCell& eval_return = table.rows[0].metric(run_metric("eval_return"));
  ASSERT_TRUE(eval_return.aggregate);
  EXPECT_NEAR(eval_return.aggregate->mean, -121.1, 0.05);
  EXPECT_NEAR(eval_return.aggregate->sd, 27.4, 0.05);
  EXPECT_FALSE(eval_return.few_seeds());
  ASSERT_TRUE(table.rows[0].idle.idle_return);
  EXPECT_NEAR(*table.rows[0].idle.idle_return, -1131.0, 0.05);
  EXPECT_EQ(table.rows[0].idle.beats_idle, true);
  EXPECT_EQ(table.summaries.size(), 6u);
  fs::remove_all(out);
}

}  // namespace
}  // namespace lnt
