// Spaces and actions.
#include "lnt/core/space.hpp"

#include <limits>
#include <stdexcept>

namespace lnt {

Space Space::discrete(int64_t n) {
  if (n <= 0) throw std::invalid_argument("Space::discrete: n must be positive");
  Space s;
  s.kind = Kind::discrete;
  s.n = n;
  return s;
}

Space Space::box(std::vector<float> low, std::vector<float> high) {
  if (low.size() != high.size() || low.empty())
    throw std::invalid_argument("Space::box: low and high must have the same, non-zero size");
  Space s;
  s.kind = Kind::box;
  s.low = std::move(low);
  s.high = std::move(high);
  return s;
}

Space Space::box(int64_t dim, float low, float high) {
  return box(std::vector<float>(static_cast<size_t>(dim), low), std::vector<float>(static_cast<size_t>(dim), high));
}

Space Space::unbounded_box(int64_t dim) {
  return box(dim, -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity());
}

int64_t Space::flat_size() const { return kind == Kind::discrete ? 1 : static_cast<int64_t>(low.size()); }

std::string Space::describe() const {
  if (kind == Kind::discrete) return "Discrete(" + std::to_string(n) + ")";
  return "Box(" + std::to_string(low.size()) + ")";
}

Action Action::for_space(const Space& space) {
  Action a;
  if (!space.is_discrete()) a.values.assign(space.low.size(), 0.0f);
  return a;
}

void random_action(const Space& space, std::mt19937_64& rng, Action& action) {
  if (space.is_discrete()) {
    action.index = std::uniform_int_distribution<int64_t>(0, space.n - 1)(rng);
    return;
  }
  for (size_t i = 0; i < action.values.size(); ++i)
    action.values[i] = std::uniform_real_distribution<float>(space.low[i], space.high[i])(rng);
}

}  // namespace lnt
