// `lnt render` of a MuJoCo run, after it resumed bit for bit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

// The same on a MuJoCo task: the simulator's state is checkpointed exactly;
// then lnt render draws the run's policies and a task's initial state.
TEST(Cli, MujocoRunResumesBitForBitAndRenders) {
  const fs::path dir = temp_dir("mujoco");
  const std::string common = "train " LNT_SOURCE_DIR
                             "/configs/cliff-cheetah-lnt.toml env.horizon=100 "
                             "run.eval_every_steps=600 run.eval_episodes=1 forward.learning_starts=300 "
                             "reset.learning_starts=300 forward.hidden=[32,32] reset.hidden=[32,32] "
                             "forward.batch_size=32 reset.batch_size=32 reset.ensemble_size=2 --no-plots --no-progress "
                             "run.output_dir=" +
                             dir.string();
  const auto [sa, sb] = expect_resume_equals_straight(dir, common, 1200, 600);
  EXPECT_EQ(sa["counters"]["simulation_failures"], 0);

  const Output video = lnt("render " + (dir / "straight").string() + " --steps 15 --width 160 --height 120 --out " +
                           (dir / "rollout.mp4").string());
  ASSERT_EQ(video.code, 0) << video.text;
  EXPECT_GT(fs::file_size(dir / "rollout.mp4"), 1000u);
  const Output strip = lnt("render " + (dir / "straight").string() +
                           " --steps 15 --frames 3 --width 160 "
                           "--height 120 --out " +
                           (dir / "strip.png").string());
  ASSERT_EQ(strip.code, 0) << strip.text;
  EXPECT_GT(fs::file_size(dir / "strip.png"), 1000u);
  EXPECT_NE(strip.text.find(": 3 frames from the start and "), std::string::npos) << strip.text;
  const Output task = lnt("render --env pusher --width 160 --height 120 --out " + (dir / "pusher.png").string());
  ASSERT_EQ(task.code, 0) << task.text;
  EXPECT_TRUE(fs::exists(dir / "pusher.png"));

  // the gridworlds draw their tiles and the agent on the software canvas
  const Output grid = lnt("render --env gridworld-8x8 --width 160 --height 160 --out " + (dir / "grid.png").string());
  ASSERT_EQ(grid.code, 0) << grid.text;
  EXPECT_GT(fs::file_size(dir / "grid.png"), 500u);
  const Output pendulum =
      lnt("render --env pendulum --width 120 --height 120 --out " + (dir / "pendulum.png").string());
  ASSERT_EQ(pendulum.code, 0) << pendulum.text;
  EXPECT_GT(fs::file_size(dir / "pendulum.png"), 500u);
  const Output gif = lnt("render --env pusher --out " + (dir / "x.gif").string());
  EXPECT_EQ(gif.code, 2);
  EXPECT_NE(gif.text.find("must end in .mp4"), std::string::npos) << gif.text;
  EXPECT_EQ(lnt("render " + (dir / "nothing").string() + " --out " + (dir / "y.mp4").string()).code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
