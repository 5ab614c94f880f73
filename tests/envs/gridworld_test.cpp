// Gridworld dynamics, rewards, absorbing cells and map validation.
#include "lnt/envs/gridworld.hpp"

#include <gtest/gtest.h>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

struct Grid {
  GridWorld env;
  std::vector<float> obs;
  explicit Grid(std::vector<std::string> map) : env(std::move(map)), obs(env.observation_space().flat_size()) {
    env.reset(0, obs);
  }
  StepResult step(int64_t a) { return env.step(Action{a, {}}, obs); }
};

constexpr int64_t left = 0, down = 1, right = 2, up = 3;

TEST(GridWorld, FrozenLakeMovesAndOneHotObservation) {
  Grid g(frozen_lake_4x4());
  EXPECT_EQ(g.env.observation_space().flat_size(), 16);
  EXPECT_EQ(g.env.action_space().n, 4);
  EXPECT_EQ(g.obs[0], 1.0f);
  g.step(right);
  EXPECT_EQ(g.env.grid_cell(), 1);
  EXPECT_EQ(g.obs[1], 1.0f);
  EXPECT_EQ(g.obs[0], 0.0f);
  g.step(up);  // the border stops the move
  EXPECT_EQ(g.env.grid_cell(), 1);
  g.step(left);
  g.step(left);
  EXPECT_EQ(g.env.grid_cell(), 0);
}

TEST(GridWorld, RewardsAndResetDone) {
  Grid g(frozen_lake_4x4());
  StepResult r = g.step(left);  // stays on the start cell
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_TRUE(r.reset_done);
  EXPECT_EQ(r.reset_reward, 0.0);
  r = g.step(down);
  EXPECT_FALSE(r.reset_done);
  EXPECT_EQ(r.reset_reward, -1.0);
  EXPECT_FALSE(r.terminated);
}

TEST(GridWorld, GoalIsReversibleAndDoesNotTerminate) {
  Grid g(frozen_lake_4x4());
  for (int64_t a : {down, down, right, down, right}) EXPECT_FALSE(g.step(a).success);
  StepResult r = g.step(right);  // (3,3): G
  EXPECT_EQ(g.env.grid_cell(), 15);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_FALSE(r.terminated);
  EXPECT_FALSE(r.irreversible);
  EXPECT_EQ(r.cost, 0.0);
  r = g.step(up);  // leaving the goal is possible
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_EQ(g.env.grid_cell(), 11);  // (2,3) is a hole in FrozenLake 4x4
  EXPECT_TRUE(r.irreversible);
}

TEST(GridWorld, HolesAbsorbWithoutDoneSignal) {
  Grid g(frozen_lake_4x4());
  g.step(right);
  StepResult r = g.step(down);  // (1,1): H
  EXPECT_EQ(g.env.grid_cell(), 5);
  EXPECT_TRUE(r.irreversible);
  EXPECT_EQ(r.cost, 1.0);  // the failure signal a failure critic learns from
  EXPECT_FALSE(r.terminated);
  for (int64_t a : {left, down, right, up}) {
    r = g.step(a);
    EXPECT_EQ(g.env.grid_cell(), 5);
    EXPECT_EQ(r.reward, -1.0);
    EXPECT_EQ(r.reset_reward, -1.0);
    EXPECT_FALSE(r.reset_done);
  }
}

TEST(GridWorld, AbsorbingGoalRewardsButTraps) {
  Grid g(absorbing_goal_4x4());
  for (int64_t a : {down, down, right, right}) g.step(a);  // (2,2)
  StepResult r = g.step(right);                            // (2,3): A
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.reward, 0.0);
  EXPECT_TRUE(r.irreversible);
  r = g.step(down);
  EXPECT_EQ(g.env.grid_cell(), 11);
  EXPECT_EQ(r.reward, 0.0);
}

TEST(GridWorld, AdjacencyToAbsorbingCells) {
  GridWorld env(frozen_lake_4x4());
  const GridLayout& l = *env.grid_layout();
  EXPECT_FALSE(grid_next_to_absorbing(l, 0));   // start: neighbours (0,1) and (1,0) are free
  EXPECT_TRUE(grid_next_to_absorbing(l, 1));    // (0,1) above the hole (1,1)
  EXPECT_FALSE(grid_next_to_absorbing(l, 14));  // (3,2): neighbours (2,2) F, (3,1) F, (3,3) G
  EXPECT_TRUE(grid_next_to_absorbing(l, 13));   // (3,1): beside the hole (3,0)
  EXPECT_TRUE(grid_is_absorbing(l, 5));
  EXPECT_FALSE(grid_is_absorbing(l, 15));
}

TEST(GridWorld, EightByEightMap) {
  GridWorld env(frozen_lake_8x8());
  EXPECT_EQ(env.observation_space().flat_size(), 64);
  EXPECT_EQ(env.grid_layout()->at(63), 'G');
  EXPECT_EQ(env.grid_layout()->at(19), 'H');
}

TEST(GridWorld, MapValidationNamesTheProblem) {
  auto message = [](std::vector<std::string> map) {
    try {
      validate_grid_map(map);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({}).find("empty"), std::string::npos);
  EXPECT_NE(message({"SFF", "FG"}).find("row 1"), std::string::npos);
  EXPECT_NE(message({"SFX", "FFG"}).find("unknown cell 'X'"), std::string::npos);
  EXPECT_NE(message({"FFF", "FFG"}).find("0 start cells"), std::string::npos);
  EXPECT_NE(message({"SSF", "FFG"}).find("2 start cells"), std::string::npos);
  EXPECT_NE(message({"SFF", "FFH"}).find("no goal"), std::string::npos);
  EXPECT_EQ(message({"SH", "FA"}), "no error");
}

}  // namespace
}  // namespace lnt
