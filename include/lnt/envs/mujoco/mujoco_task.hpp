// The base of every MuJoCo task: physics, frame skip, actions to controls,
// seeded initial states, checkpointable state, and simulation failures turned
// into explicit step outcomes. A task adds its observation and its rewards.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "lnt/core/environment.hpp"
#include "lnt/envs/mujoco/physics.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

class MujocoTask : public Environment {
 public:
  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(uint64_t seed, std::span<float> observation) override;
  StepResult step(const Action& action, std::span<float> observation) override;
  std::vector<double> save_state() const override { return physics_.state(); }
  void load_state(const std::vector<double>& state) override { physics_.set_state(state); }

  Physics& physics() { return physics_; }
  const Physics& physics() const { return physics_; }
  int frame_skip() const { return frame_skip_; }
  // Seconds of simulated time per environment step.
  double control_timestep() const;
  // Write the observation of the current state (after load_state, say).
  void observe(std::span<float> observation) const { write_observation(observation); }
  // A view drawn by MuJoCo's offscreen renderer (EGL), width x height pixels.
  std::unique_ptr<View> view(int width, int height);

 protected:
  MujocoTask(Physics physics, int frame_skip, Space observation_space, Space action_space);

  // Put the physics in an initial state drawn from `rng` (reset() has already
  // restored the model's reference configuration).
  virtual void place_initial_state(std::mt19937_64& rng) = 0;
  virtual void write_observation(std::span<float> observation) const = 0;
  // Rewards and flags of the current state after `control` was applied.
  virtual StepResult evaluate(std::span<const double> control) const = 0;
  // qpos before the step that evaluate() scores (a displacement over the step, say).
  std::span<const double> previous_qpos() const { return previous_qpos_; }

  // How perturb_initial_state draws the velocities' noise.
  enum class VelocityNoise { normal, uniform };
  // Add uniform noise in [-scale, scale] to every qpos and noise of `velocity_scale` to every
  // qvel (Gaussian of that sd, or uniform in [-velocity_scale, velocity_scale]): the usual
  // randomised start.
  void perturb_initial_state(std::mt19937_64& rng, double scale, double velocity_scale,
                             VelocityNoise velocity_noise = VelocityNoise::normal);
  // Write the first `positions` qpos and `velocities` qvel values, the
  // velocities clipped to [-velocity_clip, velocity_clip].
  void write_joint_state(std::span<float> observation, int positions, int velocities,
                         double velocity_clip = 1e300) const;

 private:
  Physics physics_;
  int frame_skip_;
  Space observation_space_;
  Space action_space_;
  std::vector<double> control_;        // Clipped action, preallocated.
  std::vector<double> previous_qpos_;  // qpos before the current step, preallocated.
};

// An observation box without bounds but for entries `first_clipped` on,
// velocities clipped to [-clip, clip].
Space velocity_clipped_box(int64_t size, int64_t first_clipped, double clip);

// Reset a MuJoCo task, set one qpos coordinate (its root's x past an edge,
// say) and let it go for `steps` idle steps; returns the last (a scripted fall).
StepResult displace_and_wait(MujocoTask& task, int qpos_index, double value, int steps);

// The spec every MuJoCo task shares: tags "mujoco" and "continuous" first,
// rewards per step in [0, 1], drawn by MuJoCo, built by Task's default
// constructor (where it has none, the caller sets make).
template <class Task>
EnvSpec mujoco_task_spec(std::string name, std::string description, std::vector<std::string> tags, int64_t horizon) {
  EnvSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.tags = {"mujoco", "continuous"};
  spec.tags.insert(spec.tags.end(), tags.begin(), tags.end());
  spec.default_horizon = horizon;
  spec.reward_low = 0.0;
  spec.reward_high = 1.0;
  if constexpr (std::is_default_constructible_v<Task>)
    spec.make = [](const EnvConfig&) -> std::unique_ptr<Environment> { return std::make_unique<Task>(); };
  spec.view = [](Environment& env, int width, int height) { return static_cast<MujocoTask&>(env).view(width, height); };
  return spec;
}

// One coordinate of qpos or qvel and the value a scripted state gives it.
struct Coordinate {
  int index;
  double value;
};

// Reset a MuJoCo task (seed 0), set some qpos and qvel coordinates and take
// `steps` idle steps; returns the last.
StepResult place_and_wait(MujocoTask& task, const std::vector<Coordinate>& qpos, const std::vector<Coordinate>& qvel,
                          int steps);

// A scripted state for a task's spec (its forward goal, say): place_and_wait.
inline std::function<StepResult(Environment&)> scripted_state(std::vector<Coordinate> qpos,
                                                              std::vector<Coordinate> qvel, int steps = 1) {
  return [=](Environment& env) { return place_and_wait(static_cast<MujocoTask&>(env), qpos, qvel, steps); };
}

// The cliff tasks' reset rewards (env.reset_reward): "shaped", lnt's default,
// and "paper", the paper's code's sparse [score > 0.7] - 1 whose reset set is
// its score with the zero action above 0.7 (abs(x) < 0.5, whatever the posture).
// `paper_done_above`: what the paper's reward is above in its reset set (its
// walker scores the action's effort, its reset test the zero action's: -1 there).
inline std::vector<ResetRewardSpec> cliff_reset_rewards(double paper_done_above = -0.3) {
  return {ResetRewardSpec{"shaped", -1.0, -0.3}, ResetRewardSpec{"paper", -1.0, paper_done_above}};
}

// Whether an [env] section asks a cliff task for the paper's reset reward.
inline bool paper_reset_reward(const EnvConfig& config) { return config.reset_reward == "paper"; }

// A fall for a task's spec: displace_and_wait on coordinate `qpos_index`.
inline std::function<StepResult(Environment&)> fall_by_displacing(int qpos_index, double value, int steps) {
  return [=](Environment& env) { return displace_and_wait(static_cast<MujocoTask&>(env), qpos_index, value, steps); };
}

}  // namespace lnt
