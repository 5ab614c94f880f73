// Early-abort rules.
#include "lnt/core/abort_rule.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace lnt {

namespace {

// The ensemble's vote: `unsafe` judges each value (optimistic: all must be
// unsafe, pessimistic: any) or their mean (realistic).
template <class Unsafe>
bool ensemble_says_unsafe(AbortRule rule, std::span<const float> values, Unsafe unsafe) {
  assert(!values.empty());
  auto one = [&unsafe](float v) { return unsafe(static_cast<double>(v)); };
  switch (rule) {
    case AbortRule::optimistic:
      return std::all_of(values.begin(), values.end(), one);
    case AbortRule::pessimistic:
      return std::any_of(values.begin(), values.end(), one);
    case AbortRule::realistic:
      return unsafe(std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size()));
  }
  return false;
}

}  // namespace

bool should_abort(AbortRule rule, std::span<const float> q, double q_min) {
  return ensemble_says_unsafe(rule, q, [q_min](double v) { return v < q_min; });
}

double failure_risk(AbortRule rule, std::span<const float> p) {
  assert(!p.empty());
  switch (rule) {
    case AbortRule::optimistic:
      return *std::min_element(p.begin(), p.end());
    case AbortRule::pessimistic:
      return *std::max_element(p.begin(), p.end());
    case AbortRule::realistic:
      break;
  }
  return std::accumulate(p.begin(), p.end(), 0.0) / static_cast<double>(p.size());
}

bool should_abort_on_failure(AbortRule rule, std::span<const float> p, double epsilon) {
  // all K above epsilon is the smallest above it, any of them the largest
  return failure_risk(rule, p) > epsilon;
}

}  // namespace lnt
