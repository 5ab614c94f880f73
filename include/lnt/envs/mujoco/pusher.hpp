// pusher: a planar 3-joint arm pushes a puck across a table to a goal; the
// reset task pushes it back to where it started. A puck pushed beyond the
// arm's reach is lost for good: that is the irreversible state.
#pragma once

#include <array>

#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (10): arm joint angles (3), puck x, y (the 5 qpos), arm joint
// velocities (3), fingertip x, y. Action (3): joint torques in [-2, 2].
// 0.05 s per step (frame skip 5).
// With r(d) = distance_reward(d, 0.7, 0.2) (1 at 0, 0 from 0.7 m on):
// forward reward 0.5*r(|puck - goal|) + 0.375*r(|puck - fingertip|) + 0.125*r(|a|),
// in [0, 1]; the reset reward is the same with the puck's start in place of
// the goal, shifted by -1 into [-1, 0]; reset_done when the unshifted value is
// above 0.7 and the puck is within 0.1 m of its start (the reward alone can
// pass 0.7 with the puck lost out of reach, the fingertip near it). Irreversible: the puck more than 0.6 m from the arm's base.
// Success: the puck within 0.05 m of the goal.
class Pusher : public MujocoTask {
 public:
  static constexpr std::array<double, 2> kGoal{0.3, 0.25};
  static constexpr std::array<double, 2> kPuckStart{0.35, -0.15};
  static constexpr std::array<double, 3> kArmStart{0.213, -2.066, 1.853};
  static constexpr double kOutOfReach = 0.6;
  static constexpr double kStartRadius = 0.1;

  Pusher();

  // The task reward for a puck `to_target` from its target and `to_fingertip`
  // from the fingertip, with action norm `effort`; in [0, 1].
  static double push_reward(double to_target, double to_fingertip, double effort);

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  int fingertip_;
};

// The registered task "pusher".
EnvSpec pusher_spec();

}  // namespace lnt
