// hopper: Gymnasium's Hopper-v4 body on a flat floor, written for this
// project, with the paper's twist: leaving the healthy ranges is a fall
// (irreversible, cost 1) that ends the episode only in plain RL
// (env.terminate_on_fall = true); with Leave No Trace the hopper lies where it
// fell and the reset agent must stand it up.
#pragma once

#include <span>

#include "lnt/core/state_variables.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (11): qpos without rootx (height, pitch, 3 joint angles) and qvel
// (6) clipped to [-10, 10]. Action (3): joint torques in [-1, 1]. 0.008 s per
// step (RK4 at 0.002 s, frame skip 4), 1,000 steps.
// Healthy: height > 0.7, |pitch| < 0.2, every other qpos and every qvel within
// (-100, 100) (Gymnasium's ranges).
// Forward reward: 1 while healthy + the x displacement over the step / 0.008 s
// - 0.001 |a|^2 (Gymnasium's, which pays the 1 only while healthy).
// Reset score: healthy * (0.8 + 0.2 clip(1 - |x velocity|, 0, 1)), shifted by
// -1 into [-1, 0]; reset_done: healthy and slower than 0.5 m/s (standing, not
// hopping away: a hopping hopper is the forward goal, not the reset set).
// Initial state: qpos and qvel + U(-0.005, 0.005).
class Hopper : public MujocoTask, public StateVariables {
 public:
  static constexpr double kHealthyHeight = 0.7;   // Height of the torso's frame above which it is healthy.
  static constexpr double kHealthyPitch = 0.2;    // |pitch| below which it is healthy.
  static constexpr double kHealthyState = 100.0;  // |qpos[2:]| and |qvel| below which it is healthy.
  static constexpr double kControlCost = 1e-3;    // Weight of |a|^2 in the forward reward.
  static constexpr double kRestSpeed = 0.5;       // |x velocity| below which a healthy hopper is reset.

  explicit Hopper(bool terminate_on_fall = false);

  // Gymnasium's healthy test on qpos (6) and qvel (6).
  static bool healthy(std::span<const double> qpos, std::span<const double> qvel);
  // The forward reward of a step that moved the body by `dx` in `seconds`.
  static double forward_reward(bool healthy, double dx, double seconds, std::span<const double> control);
  // The reset score before the shift, in [0, 1].
  static double reset_score(bool healthy, double x_velocity);

  // The phase records' state variables: x, x_velocity, height, pitch.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  bool terminate_on_fall_;
};

// The registered task "hopper".
EnvSpec hopper_spec();

}  // namespace lnt
