// Gridworlds of the paper: FrozenLake maps (not slippery) where holes are
// absorbing without a done signal and the goal is reversible, plus the
// didactic map with an absorbing goal. Any map can be given as rows of characters.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lnt/core/environment.hpp"
#include "lnt/core/state_variables.hpp"
#include "lnt/envs/grid_cells.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

// Cell characters of a gridworld map.
namespace grid_cell {
constexpr char start = 'S';           // The start cell: S_reset = {start}.
constexpr char free = 'F';            // Free cell.
constexpr char hole = 'H';            // Absorbing, irreversible, reward -1 forever.
constexpr char goal = 'G';            // Goal, reversible: reward 0 while on it.
constexpr char absorbing_goal = 'A';  // Goal that is absorbing: reward 0 forever, irreversible.
}  // namespace grid_cell

// A view of any grid environment (GridCells): its tiles, the agent, the phase
// (src/envs/gridworld_view.cpp). The gridworlds' EnvSpec::view.
std::unique_ptr<View> grid_view(const GridCells& grid, int width, int height);

// The FrozenLake 4x4 map.
std::vector<std::string> frozen_lake_4x4();
// The FrozenLake 8x8 map.
std::vector<std::string> frozen_lake_8x8();
// The didactic map of the paper: FrozenLake 4x4 with one goal absorbing.
std::vector<std::string> absorbing_goal_4x4();

// Whether a cell of the layout is absorbing (hole or absorbing goal).
bool grid_is_absorbing(const GridLayout& layout, int64_t cell);
// Whether a 4-neighbour of the cell is absorbing.
bool grid_next_to_absorbing(const GridLayout& layout, int64_t cell);
// The cell an action (0 left, 1 down, 2 right, 3 up) leads to; the border stops it.
int64_t grid_move(const GridLayout& layout, int64_t cell, int64_t action);

// Check a map; throws ConfigError naming the problem (ragged rows, unknown
// character, not exactly one start, no goal).
void validate_grid_map(const std::vector<std::string>& rows);

// A deterministic gridworld. Actions as FrozenLake: 0 left, 1 down, 2 right,
// 3 up; moving into the border stays. Observation: one-hot of the cell.
// Forward reward: 0 on a goal cell, -1 elsewhere (gym reward - 1).
// Reset reward: 0 on the start cell, -1 elsewhere; reset_done on the start cell.
class GridWorld : public Environment, public GridCells, public StateVariables {
 public:
  explicit GridWorld(std::vector<std::string> rows);

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(uint64_t seed, std::span<float> observation) override;
  StepResult step(const Action& action, std::span<float> observation) override;
  std::vector<double> save_state() const override { return {static_cast<double>(cell_)}; }
  void load_state(const std::vector<double>& state) override;
  const GridLayout* grid_layout() const override { return &layout_; }
  int64_t grid_cell() const override { return cell_; }
  // The phase records' state variables: the cell's row and column.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

 private:
  void write_observation(std::span<float> observation) const;

  GridLayout layout_;
  Space observation_space_;
  Space action_space_;
  int64_t start_ = 0;
  int64_t cell_ = 0;
};

// Walk from the start along a shortest path into the nearest absorbing cell;
// returns the last step (the gridworlds' scripted fall).
StepResult walk_into_absorbing_cell(GridWorld& env);

// The registered gridworlds: FrozenLake 4x4 and 8x8, and the didactic map.
EnvSpec gridworld_4x4_spec();
EnvSpec gridworld_8x8_spec();
EnvSpec gridworld_absorbing_goal_spec();

}  // namespace lnt
