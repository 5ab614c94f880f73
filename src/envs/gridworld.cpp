// Gridworld dynamics and rewards.
#include "lnt/envs/gridworld.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>

#include "lnt/core/error.hpp"

namespace lnt {

std::vector<std::string> frozen_lake_4x4() { return {"SFFF", "FHFH", "FFFH", "HFFG"}; }

std::vector<std::string> frozen_lake_8x8() {
  return {"SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF", "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"};
}

std::vector<std::string> absorbing_goal_4x4() { return {"SFFF", "FHFH", "FFFA", "HFFG"}; }

bool grid_is_absorbing(const GridLayout& layout, int64_t cell) {
  const char c = layout.at(cell);
  return c == grid_cell::hole || c == grid_cell::absorbing_goal;
}

bool grid_next_to_absorbing(const GridLayout& layout, int64_t cell) {
  for (int64_t a = 0; a < 4; ++a) {
    const int64_t n = grid_move(layout, cell, a);
    if (n != cell && grid_is_absorbing(layout, n)) return true;
  }
  return false;
}

int64_t grid_move(const GridLayout& layout, int64_t cell, int64_t action) {
  int64_t r = cell / layout.cols, c = cell % layout.cols;
  switch (action) {
    case 0:
      c = std::max<int64_t>(c - 1, 0);
      break;
    case 1:
      r = std::min<int64_t>(r + 1, layout.rows - 1);
      break;
    case 2:
      c = std::min<int64_t>(c + 1, layout.cols - 1);
      break;
    case 3:
      r = std::max<int64_t>(r - 1, 0);
      break;
    default:
      break;
  }
  return r * layout.cols + c;
}

void validate_grid_map(const std::vector<std::string>& rows) {
  if (rows.empty() || rows.front().empty())
    throw ConfigError(
        "env.map: the map is empty; give rows of characters, e.g. [\"SFFF\", \"FHFH\", \"FFFH\", \"HFFG\"]");
  int starts = 0, goals = 0;
  for (size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != rows.front().size())
      throw ConfigError("env.map: row " + std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                        " cells, row 0 has " + std::to_string(rows.front().size()) +
                        "; all rows must have the same length");
    for (char c : rows[r]) {
      switch (c) {
        case grid_cell::start:
          ++starts;
          break;
        case grid_cell::goal:
        case grid_cell::absorbing_goal:
          ++goals;
          break;
        case grid_cell::free:
        case grid_cell::hole:
          break;
        default:
          throw ConfigError(std::string("env.map: unknown cell '") + c + "' in row " + std::to_string(r) +
                            "; allowed: S (start), F (free), H (hole), G (goal), A (absorbing goal)");
      }
    }
  }
  if (starts != 1)
    throw ConfigError("env.map: the map has " + std::to_string(starts) + " start cells 'S'; it needs exactly one");
  if (goals == 0) throw ConfigError("env.map: the map has no goal cell 'G' or 'A'");
}

GridWorld::GridWorld(std::vector<std::string> rows) {
  validate_grid_map(rows);
  layout_.rows = static_cast<int64_t>(rows.size());
  layout_.cols = static_cast<int64_t>(rows.front().size());
  layout_.cells = std::move(rows);
  observation_space_ = Space::box(layout_.rows * layout_.cols, 0.0f, 1.0f);
  action_space_ = Space::discrete(4);
  for (int64_t c = 0; c < layout_.rows * layout_.cols; ++c)
    if (layout_.at(c) == grid_cell::start) start_ = c;
  cell_ = start_;
}

void GridWorld::write_observation(std::span<float> observation) const {
  std::fill(observation.begin(), observation.end(), 0.0f);
  observation[static_cast<size_t>(cell_)] = 1.0f;
}

void GridWorld::reset(uint64_t /*seed: the start cell is fixed*/, std::span<float> observation) {
  cell_ = start_;
  write_observation(observation);
}

void GridWorld::load_state(const std::vector<double>& state) {
  const int64_t cells = layout_.rows * layout_.cols;
  if (state.size() != 1 || state[0] < 0 || state[0] >= static_cast<double>(cells))
    throw std::invalid_argument("GridWorld::load_state: not a cell of this map");
  cell_ = static_cast<int64_t>(state[0]);
}

StepResult GridWorld::step(const Action& action, std::span<float> observation) {
  // absorbing cells keep the agent whatever it does
  if (!grid_is_absorbing(layout_, cell_)) cell_ = grid_move(layout_, cell_, action.index);
  write_observation(observation);

  const char here = layout_.at(cell_);
  StepResult r;
  r.success = here == grid_cell::goal || here == grid_cell::absorbing_goal;
  r.reward = r.success ? 0.0 : -1.0;
  r.reset_done = cell_ == start_;
  r.reset_reward = r.reset_done ? 0.0 : -1.0;
  r.irreversible = grid_is_absorbing(layout_, cell_);
  r.cost = r.irreversible ? 1.0 : 0.0;  // in a hole: the cell is observed
  return r;
}

StepResult walk_into_absorbing_cell(GridWorld& env) {
  const GridLayout& layout = *env.grid_layout();
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  env.reset(0, obs);
  const int64_t cells = layout.rows * layout.cols, start = env.grid_cell();
  std::vector<int64_t> parent(static_cast<size_t>(cells), -1), via(static_cast<size_t>(cells), -1);
  std::deque<int64_t> queue{start};
  parent[static_cast<size_t>(start)] = start;
  int64_t target = -1;
  while (!queue.empty() && target < 0) {
    const int64_t cell = queue.front();
    queue.pop_front();
    for (int64_t a = 0; a < 4 && target < 0; ++a) {
      const int64_t next = grid_move(layout, cell, a);
      if (parent[static_cast<size_t>(next)] >= 0) continue;
      parent[static_cast<size_t>(next)] = cell;
      via[static_cast<size_t>(next)] = a;
      if (grid_is_absorbing(layout, next))
        target = next;
      else
        queue.push_back(next);
    }
  }
  std::vector<int64_t> path;
  for (int64_t c = target; c >= 0 && c != start; c = parent[static_cast<size_t>(c)])
    path.push_back(via[static_cast<size_t>(c)]);
  StepResult last;
  for (auto a = path.rbegin(); a != path.rend(); ++a) last = env.step(Action{*a, {}}, obs);
  return last;
}

namespace {

EnvSpec gridworld_spec(std::string name, std::string description, int64_t horizon,
                       std::vector<std::string> (*default_map)()) {
  EnvSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.tags = {"gridworld", "discrete"};
  spec.default_horizon = horizon;
  spec.reward_low = -1.0;
  spec.reward_high = 0.0;
  spec.scripted_fall = [](Environment& env) { return walk_into_absorbing_cell(static_cast<GridWorld&>(env)); };
  spec.check_config = [](const EnvConfig& c) {
    if (!c.map.empty()) validate_grid_map(c.map);
  };
  spec.make = [default_map](const EnvConfig& c) {
    return std::make_unique<GridWorld>(c.map.empty() ? default_map() : c.map);
  };
  spec.view = [](Environment& env, int width, int height) {
    return grid_view(static_cast<GridWorld&>(env), width, height);
  };
  return spec;
}

}  // namespace

EnvSpec gridworld_4x4_spec() {
  return gridworld_spec("gridworld-4x4", "FrozenLake 4x4, not slippery, absorbing holes, reversible goal", 30,
                        frozen_lake_4x4);
}

EnvSpec gridworld_8x8_spec() {
  return gridworld_spec("gridworld-8x8", "FrozenLake 8x8, not slippery, absorbing holes, reversible goal", 100,
                        frozen_lake_8x8);
}

EnvSpec gridworld_absorbing_goal_spec() {
  return gridworld_spec("gridworld-absorbing-goal",
                        "the paper's didactic 4x4 map: two goals of equal reward, one absorbing", 30,
                        absorbing_goal_4x4);
}

const std::vector<std::string>& GridWorld::state_variable_names() const {
  static const std::vector<std::string> names{"row", "col"};
  return names;
}

void GridWorld::state_variables(std::span<double> v) const {
  v[0] = static_cast<double>(cell_ / layout_.cols);
  v[1] = static_cast<double>(cell_ % layout_.cols);
}

}  // namespace lnt
