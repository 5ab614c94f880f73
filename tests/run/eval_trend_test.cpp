// The deployed policy over a run: the last-K mean and the area under the
// evaluation curve by hand, progress.csv's evaluations with the final one,
// and a summary written before these figures getting them from its folder.
#include "lnt/run/eval_trend.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "lnt/run/run_summary.hpp"
#include "support/files.hpp"

namespace lnt {
namespace {

TEST(EvalTrend, LastKAndAreaByHand) {
  const std::vector<EvalPoint> points{{1000, 0, 0}, {2000, 10, 1}, {4000, 20, 1}, {5000, -10, 0}};
  const EvalTrend t = eval_trend(points, 2);
  EXPECT_EQ(t.last_k, 2);
  EXPECT_EQ(t.evaluations, 4);
  EXPECT_DOUBLE_EQ(t.last_k_return, 5.0);   // (20 - 10) / 2
  EXPECT_DOUBLE_EQ(t.last_k_success, 0.5);  // (1 + 0) / 2
  // trapezoids over 4,000 steps: 1000 * 5 + 2000 * 15 + 1000 * 5 = 40,000
  EXPECT_DOUBLE_EQ(t.return_auc, 10.0);
  // 1000 * 0.5 + 2000 * 1 + 1000 * 0.5 = 3,000
  EXPECT_DOUBLE_EQ(t.success_auc, 0.75);
  // K above the evaluations on record: all of them
  EXPECT_DOUBLE_EQ(eval_trend(points, 10).last_k_return, 5.0);  // (0 + 10 + 20 - 10) / 4
  EXPECT_EQ(eval_trend(points, 10).evaluations, 4);
  // one evaluation: its value everywhere
  const EvalTrend one = eval_trend({{300, 7, 1}}, 5);
  EXPECT_DOUBLE_EQ(one.last_k_return, 7.0);
  EXPECT_DOUBLE_EQ(one.return_auc, 7.0);
  EXPECT_DOUBLE_EQ(one.success_auc, 1.0);
  EXPECT_EQ(eval_trend({}, 5).evaluations, 0);
}

TEST(EvalTrend, ProgressRowsThenTheFinalEvaluation) {
  const auto dir = testing::temp_dir("eval_trend");
  std::ofstream(dir / "progress.csv") << "episode,env_steps,eval_return,eval_success,wall_seconds\n"
                                         "1,100,,,0.1\n"
                                         "2,200,-3.5,0,0.2\n"
                                         "3,300,,,0.3\n"
                                         "4,400,2,1,0.4\n";
  EvalResult final_eval;
  final_eval.mean_return = 4;
  final_eval.success_rate = 1;
  // the final evaluation at a later step comes after the rows'
  std::vector<EvalPoint> points = run_evaluations(dir / "progress.csv", final_eval, 450);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].env_steps, 200);
  EXPECT_DOUBLE_EQ(points[0].mean_return, -3.5);
  EXPECT_DOUBLE_EQ(points[1].success_rate, 1.0);
  EXPECT_EQ(points[2].env_steps, 450);
  EXPECT_DOUBLE_EQ(points[2].mean_return, 4.0);
  // at the step of the last row's evaluation, it replaces that one
  points = run_evaluations(dir / "progress.csv", final_eval, 400);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[1].mean_return, 4.0);
  // no file: the final evaluation alone
  points = run_evaluations(dir / "none.csv", final_eval, 450);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].env_steps, 450);
  std::filesystem::remove_all(dir);
}

TEST(EvalTrend, AnOlderSummaryGetsItFromItsFolder) {
  const auto dir = testing::temp_dir("eval_trend_summary");
  RunSummary s;
  s.counters.env_steps = 400;
  s.final_eval.mean_return = 6;
  s.final_eval.success_rate = 1;
  nlohmann::json j = s;
  ASSERT_FALSE(j.contains("eval_trend"));  // as lnt wrote it before the trend existed
  std::ofstream(dir / "summary.json") << j.dump();
  std::ofstream(dir / "progress.csv") << "episode,env_steps,eval_return,eval_success\n1,200,2,0\n2,300,4,1\n";
  // no config.toml: K is the default, 5
  RunSummary read = read_run_summary(dir);
  ASSERT_TRUE(read.eval_trend.has_value());
  EXPECT_EQ(read.eval_trend->last_k, 5);
  EXPECT_EQ(read.eval_trend->evaluations, 3);
  EXPECT_DOUBLE_EQ(read.eval_trend->last_k_return, 4.0);  // (2 + 4 + 6) / 3
  std::ofstream(dir / "config.toml") << "[run]\neval_last_k = 2\n";
  read = read_run_summary(dir);
  EXPECT_EQ(read.eval_trend->last_k, 2);
  EXPECT_DOUBLE_EQ(read.eval_trend->last_k_return, 5.0);
  EXPECT_DOUBLE_EQ(read.eval_trend->last_k_success, 1.0);
  // a summary that has one keeps it
  s.eval_trend = eval_trend({{400, 1, 0}}, 1);
  std::ofstream(dir / "summary.json") << nlohmann::json(s).dump();
  EXPECT_DOUBLE_EQ(read_run_summary(dir).eval_trend->last_k_return, 1.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lnt
