// The deployed policy over a run, not one snapshot of it: the mean of the
// last K evaluations and the area under the evaluation curve, next to the
// final evaluation. Computed from progress.csv and the final evaluation, so a
// run folder written before these figures existed gets them too.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "lnt/trainer/evaluation.hpp"

namespace lnt {

// One deployed evaluation: when it ran and what it gave.
struct EvalPoint {
  int64_t env_steps = 0;
  double mean_return = 0.0;
  double success_rate = 0.0;
};

struct EvalTrend {
  int64_t last_k = 0;          // K asked for ([run] eval_last_k).
  int64_t evaluations = 0;     // Evaluations on record, the final one included.
  double last_k_return = 0.0;  // Mean over the last min(K, evaluations) evaluations.
  double last_k_success = 0.0;
  double return_auc = 0.0;   // Area under the evaluation curve (trapezoids over env
  double success_auc = 0.0;  // steps) divided by its span: the curve's mean over the
                             // run. One evaluation: its value.
};

// The trend of `points` (in the order of env steps); no points: zeros.
EvalTrend eval_trend(const std::vector<EvalPoint>& points, int64_t last_k);

// The evaluations of progress.csv's rows (those with an eval_return), then
// `final_eval` at `final_steps`, which replaces a row's evaluation made at the
// same step. A missing or unreadable file gives the final evaluation only.
std::vector<EvalPoint> run_evaluations(const std::filesystem::path& progress_csv, const EvalResult& final_eval,
                                       int64_t final_steps);

}  // namespace lnt
