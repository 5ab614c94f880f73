// cliff-walker: Walker2d on a platform from x = -2 (a wall) to x = 6, ending
// in a cliff above a ditch 2 m wide and 1.95 m deep, walled at x = 8 (the
// paper's geometry). The forward task runs at 2 m/s standing tall; the reset task
// walks back, standing, to the start line x = 0. The pit is irreversible.
#pragma once

#include "lnt/core/state_variables.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (18): qpos (rootx, rootz, rooty, 6 joint angles) and qvel (9)
// clipped to [-10, 10]. Action (6): joint torques in [-1, 1]. 0.01 s per
// step (RK4 at 0.002 s, frame skip 5, as the paper's code).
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
// env.reset_reward = "paper" gives the paper's sparse reset reward instead (paper_reset_score);
// "standing" counts the location only while the walker stands (standing_reset_score), so that
// its best reset reward is where its reset set is: with "shaped", lying at the start line
// (-0.25 a step) pays more than standing still 1 m from it (-0.42), which the reset set refuses.
class CliffWalker : public MujocoTask, public StateVariables {
 public:
  static constexpr double kCliffX = 6.0;
  static constexpr double kPlatformBack = -2.0;  // The platform's near edge, with a wall on it.
  static constexpr double kFarWallX = 8.0;       // The ditch's far wall.
  static constexpr double kFallenZ = -0.5;
  static constexpr double kStandingHeight = 1.0;  // Torso height above which the walker stands.
  static constexpr double kRestSpeed = 1.0;       // |x velocity| below which it counts as at rest.

  // Which reset reward (env.reset_reward).
  enum class ResetReward { shaped, paper, standing };

  // `paper_reset`: the paper's sparse reset reward (env.reset_reward = "paper").
  explicit CliffWalker(bool paper_reset = false);
  explicit CliffWalker(ResetReward reset_reward);

  static double run_reward(double x_velocity);
  static double stand_reward(double torso_height);
  static double location_reward(double x);
  // The paper's stand term: clip(0.25 h + 0.25 [h > 1.2] + 0.5 [h >= 0.7], 0, 1).
  static double paper_stand_reward(double torso_height);
  // The paper's reset score: 0.5 (0.8 [|x| < 0.5] + 0.2 (1 - 0.2|x|)) + 0.25
  // paper stand + 0.25 control, not clipped; its reset reward is [score > 0.7]
  // - 1, its reset set the score with the zero action above 0.7 (|x| < 0.5).
  static double paper_reset_score(double x, double torso_height, double control);
  // The "standing" reset score: 0.5 location * stand + 0.25 stand + 0.25 control, in [0, 1].
  static double standing_reset_score(double x, double torso_height, double control);

  // The phase records' state variables: x, x_velocity, torso_height, pitch.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  int torso_;
  ResetReward reset_reward_;
};

// The registered task "cliff-walker".
EnvSpec cliff_walker_spec();

}  // namespace lnt
