// cliff-cheetah: HalfCheetah on a platform from x = -2 (a wall) to x = 14,
// ending in a cliff above a ditch 2 m wide and 1.95 m deep, walled at x = 16
// (the paper's geometry): a body in the ditch cannot run on. The forward task
// runs at 9-11 m/s; the reset task brings the cheetah back, upright, to the
// start line x = 0. Falling into the ditch is irreversible: nothing climbs back up.
#pragma once

#include "lnt/core/state_variables.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (18): qpos (rootx, rootz, rooty, 6 joint angles) and qvel (9).
// Action (6): joint torques in [-1, 1]. 0.05 s per step (frame skip 5).
// Forward reward 1 - tolerance(x velocity, [9, 11], margin 7), in [0, 1].
// Reset reward 0.8*[|x| < 0.5] + 0.1*clip(1 - 0.2|x|, 0, 1) + 0.1*upright,
// upright = (cos pitch + 1) / 2, shifted by -1 into [-1, 0]; reset_done when
// the unshifted value is above 0.7, the torso is within 60 degrees of level and
// the cheetah moves slower than 1 m/s (the reward alone passes 0.7 upside down,
// or running backwards through the start line, from where no forward step is safe).
// Irreversible: the torso below z = -0.5 (in the pit), or the cheetah on its back
// (cos pitch below -0.5, the torso below 0.3 m), which no reset phase undid in
// lnt's pilots (0 of 122).
// env.reset_reward = "paper" gives the paper's sparse reset reward instead (paper_reset_score).
class CliffCheetah : public MujocoTask, public StateVariables {
 public:
  static constexpr double kCliffX = 14.0;           // The platform's far edge.
  static constexpr double kPlatformBack = -2.0;     // The platform's near edge, with a wall on it.
  static constexpr double kFarWallX = 16.0;         // The ditch's far wall.
  static constexpr double kFallenZ = -0.5;          // Torso height below which the cheetah is in the pit.
  static constexpr double kUprightCosine = 0.5;     // cos(pitch) above which the cheetah counts as upright.
  static constexpr double kOnItsBackCosine = -0.5;  // cos(pitch) below which, with the torso low, it lies on its back.
  static constexpr double kOnItsBackZ = 0.3;        // Torso height below which an upside-down cheetah lies on its back.
  static constexpr double kRestSpeed = 1.0;         // |x velocity| below which it counts as at rest.

  // `paper_reset`: the paper's sparse reset reward (env.reset_reward = "paper").
  explicit CliffCheetah(bool paper_reset = false);

  // The reset reward before the shift, in [0, 1].
  static double reset_score(double x, double cos_pitch);
  // The paper's reset score: 0.8[|x| < 0.5] + 0.1 (1 - 0.2|x|) + 0.1 (1 -
  // tolerance(pitch, [-0.05, 0.05], 0.1)), not clipped; its reset reward is
  // [score > 0.7] - 1, its reset set score > 0.7 (that is, |x| < 0.5).
  static double paper_reset_score(double x, double pitch);
  // The forward reward, in [0, 1].
  static double forward_reward(double x_velocity);

  // The phase records' state variables: x, x_velocity, torso_z, pitch.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  int torso_;  // Body id of the torso.
  bool paper_reset_;
};

// The registered task "cliff-cheetah".
EnvSpec cliff_cheetah_spec();

}  // namespace lnt
