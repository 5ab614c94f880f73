// Last-K and area-under-the-curve figures of a run's deployed evaluations.
#include "lnt/run/eval_trend.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace lnt {

EvalTrend eval_trend(const std::vector<EvalPoint>& points, int64_t last_k) {
  EvalTrend t;
  t.last_k = last_k;
  t.evaluations = static_cast<int64_t>(points.size());
  if (points.empty()) return t;
  const size_t k = static_cast<size_t>(std::clamp<int64_t>(last_k, 1, t.evaluations));
  for (size_t i = points.size() - k; i < points.size(); ++i) {
    t.last_k_return += points[i].mean_return / static_cast<double>(k);
    t.last_k_success += points[i].success_rate / static_cast<double>(k);
  }
  const double span = static_cast<double>(points.back().env_steps - points.front().env_steps);
  if (points.size() == 1 || !(span > 0)) {
    t.return_auc = points.back().mean_return;
    t.success_auc = points.back().success_rate;
    return t;
  }
  for (size_t i = 1; i < points.size(); ++i) {
    const double width = static_cast<double>(points[i].env_steps - points[i - 1].env_steps) / span;
    t.return_auc += width * 0.5 * (points[i].mean_return + points[i - 1].mean_return);
    t.success_auc += width * 0.5 * (points[i].success_rate + points[i - 1].success_rate);
  }
  return t;
}

namespace {

// The fields of one CSV line (progress.csv has no quoted fields).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

bool parse(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace

std::vector<EvalPoint> run_evaluations(const std::filesystem::path& progress_csv, const EvalResult& final_eval,
                                       int64_t final_steps) {
  std::vector<EvalPoint> points;
  std::ifstream in(progress_csv);
  std::string line;
  if (in && std::getline(in, line)) {
    const std::vector<std::string> header = split(line);
    const auto column = [&](const char* name) {
      return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    const size_t steps = column("env_steps"), ret = column("eval_return"), success = column("eval_success");
    const size_t needed = std::max({steps, ret, success});
    if (needed < header.size()) {
      while (std::getline(in, line)) {
        const std::vector<std::string> fields = split(line);
        EvalPoint p;
        double s = 0;
        if (fields.size() <= needed || !parse(fields[steps], s) || !parse(fields[ret], p.mean_return) ||
            !parse(fields[success], p.success_rate))
          continue;
        p.env_steps = static_cast<int64_t>(s);
        points.push_back(p);
      }
    }
  }
  while (!points.empty() && points.back().env_steps >= final_steps) points.pop_back();
  points.push_back({final_steps, final_eval.mean_return, final_eval.success_rate});
  return points;
}

}  // namespace lnt
