// Early aborts counted per grid cell, outside the trainer, and kept across checkpoints.
#include "lnt/run/abort_map.hpp"

#include <gtest/gtest.h>

#include "lnt/envs/gridworld.hpp"
#include "lnt/envs/pendulum.hpp"
#include "support/scripted.hpp"

namespace lnt {
namespace {

using testing::ScriptedAgent;

// Two steps right along the top row of FrozenLake 4x4, then the reset critic
// vetoes the third proposal: the abort is counted at cell 2.
TEST(AbortMap, CountsEachEarlyAbortAtTheCellWhereItHappened) {
  GridWorld env(frozen_lake_4x4());
  ScriptedAgent forward([](float) { return int64_t{2}; });  // right
  // the scripted critic sees o[0] only (of a one-hot observation), so it counts its calls instead
  auto calls = std::make_shared<int>(0);
  ScriptedAgent reset([](float) { return int64_t{0}; },
                      [calls](float, int64_t) { return std::vector<float>{++*calls % 3 == 0 ? -100.0f : 0.0f}; });
  TrainerConfig config;
  config.horizon = 5;
  config.q_min = -10.0;
  config.reset_attempts = 1;
  Trainer trainer(config, env, forward, &reset, 1);
  AbortMap map(env);
  ASSERT_TRUE(map.active());
  map.attach(trainer);
  const EpisodeRecord first = trainer.run_episode();
  ASSERT_TRUE(first.early_abort);
  EXPECT_EQ(first.forward_steps, 2);
  std::vector<int64_t> expected(16, 0);
  expected[2] = 1;
  EXPECT_EQ(map.aborts_by_cell(), expected);
  const auto summary = map.summary();
  ASSERT_TRUE(summary.has_value());
  EXPECT_EQ(summary->aborts_next_to_absorbing, 0);  // (0, 2) has no absorbing neighbour
  EXPECT_EQ(summary->cells, frozen_lake_4x4());

  AbortMap restored(env);
  restored.load_state(nlohmann::json{{"aborts_by_cell", map.state()}});
  EXPECT_EQ(restored.aborts_by_cell(), expected);
  AbortMap from_old(env);  // a checkpoint from before the map kept them in the trainer's counters
  from_old.load_state(nlohmann::json{{"trainer", {{"counters", {{"aborts_by_cell", expected}}}}}});
  EXPECT_EQ(from_old.aborts_by_cell(), expected);
}

TEST(AbortMap, NothingWithoutAGrid) {
  Pendulum env;
  AbortMap map(env);
  EXPECT_FALSE(map.active());
  EXPECT_FALSE(map.summary().has_value());
}

}  // namespace
}  // namespace lnt
