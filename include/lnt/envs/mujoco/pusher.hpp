// pusher: a planar 3-joint arm pushes a puck across a table to a goal; the
// reset task pushes it back to where it started. A puck pushed beyond the
// arm's reach is lost for good: that is the irreversible state.
#pragma once

#include <array>

#include "lnt/core/state_variables.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (10): arm joint angles (3), puck x, y (the 5 qpos), arm joint
// velocities (3), fingertip x, y. Action (3): joint torques in [-2, 2].
// 0.05 s per step (frame skip 5).
// With r(d, B) = huber_distance_reward(d, B, 0.2) (1 at 0, 0 from B on; the
// paper's true Huber loss, delta 0.2):
// forward reward 0.5*r(|puck - goal|, 0.7) + 0.375*r(|puck - fingertip|, 0.7)
// + 0.125*r(|a|, 3.464), in [0, 1] (0.7: the puck's start-goal distance; 3.464
// = |(2, 2, 2)|, the action box's corner, as in the paper's code); the reset reward is the same with the puck's start
// in place of the goal, shifted by -1 into [-1, 0]; reset_done when the unshifted value is above 0.7 and the puck is
// within 0.1 m of its start (the reward alone can pass 0.7 with the puck lost out of reach, the fingertip near it).
// Irreversible: the puck more than 0.6 m from the arm's base. Success: the puck within 0.05 m of the goal.
class Pusher : public MujocoTask, public StateVariables {
 public:
  // The paper's layout around the arm's base: puck and goal mirror images,
  // 0.43 m from the base and 0.7 m apart; the arm starts stretched along x.
  static constexpr std::array<double, 2> kGoal{-0.35, 0.25};
  static constexpr std::array<double, 2> kPuckStart{0.35, 0.25};
  static constexpr double kStartToGoal = 0.7;               // Distance cap of the reward terms.
  static constexpr double kEffortCap = 3.4641016151377544;  // |(2, 2, 2)|.
  static constexpr double kPuckNoise = 0.05;                // The puck's start: kPuckStart + U(-0.05, 0.05) each.
  static constexpr double kArmVelocityNoise = 0.005;        // The arm's joint velocities: U(-0.005, 0.005).
  static constexpr double kOutOfReach = 0.6;
  static constexpr double kStartRadius = 0.1;

  Pusher();

  // The task reward for a puck `to_target` from its target and `to_fingertip`
  // from the fingertip, with action norm `effort`; in [0, 1].
  static double push_reward(double to_target, double to_fingertip, double effort);

  // The phase records' state variables: puck_to_start, puck_to_goal, puck_to_fingertip, puck_to_base.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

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
