// cliff-walker: Walker2d on a platform from x = -2 to x = 6, ending in a cliff
// above a pit. The forward task runs at 2 m/s standing tall; the reset task
// walks back, standing, to the start line x = 0. The pit is irreversible.
#pragma once

#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (18): qpos (rootx, rootz, rooty, 6 joint angles) and qvel (9)
// clipped to [-10, 10]. Action (6): joint torques in [-1, 1]. 0.008 s per
// step (frame skip 4).
// Forward reward 0.5*run + 0.25*stand + 0.25*control, in [0, 1]:
//   run = clip(1 - 0.2*huber(x velocity - 2, 0.1), 0, 1),
//   stand = 1 - tolerance(torso height, [1.2, inf), margin 0.5) (0.05 at 0.7 m),
//   control = clip(1 - 0.05*a.a, 0, 1).
// Reset reward 0.5*location + 0.25*stand + 0.25*control, location =
// 0.8*[|x| < 0.5] + 0.2*clip(1 - 0.2|x|, 0, 1); shifted by -1 into [-1, 0];
// reset_done when the unshifted value is above 0.7, the torso is above 1 m and
// the walker moves slower than 1 m/s (the reward alone passes 0.7 lying on the
// ground, or walking through the start line).
// Irreversible: the torso below z = -0.5 (in the pit).
class CliffWalker : public MujocoTask {
 public:
  static constexpr double kCliffX = 6.0;
  static constexpr double kPlatformBack = -2.0;
  static constexpr double kFallenZ = -0.5;
  static constexpr double kStandingHeight = 1.0;  // Torso height above which the walker stands.
  static constexpr double kRestSpeed = 1.0;        // |x velocity| below which it counts as at rest.

  CliffWalker();

  static double run_reward(double x_velocity);
  static double stand_reward(double torso_height);
  static double location_reward(double x);

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  int torso_;
};

// The registered task "cliff-walker".
EnvSpec cliff_walker_spec();

}  // namespace lnt
