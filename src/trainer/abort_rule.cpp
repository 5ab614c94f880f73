// Early-abort rules.
#include "lnt/trainer/abort_rule.hpp"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace lnt {

bool should_abort(AbortRule rule, std::span<const float> q, double q_min) {
  assert(!q.empty());
  auto below = [q_min](float v) { return static_cast<double>(v) < q_min; };
  switch (rule) {
    case AbortRule::optimistic:
      return std::all_of(q.begin(), q.end(), below);
    case AbortRule::pessimistic:
      return std::any_of(q.begin(), q.end(), below);
    case AbortRule::realistic: {
      double sum = std::accumulate(q.begin(), q.end(), 0.0);
      return sum / static_cast<double>(q.size()) < q_min;
    }
  }
  return false;
}

}  // namespace lnt
