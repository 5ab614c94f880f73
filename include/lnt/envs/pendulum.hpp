// The classic pendulum swing-up, as Gymnasium's Pendulum-v1: the smoke-test
// environment for continuous-action agents. The reset task brings the
// pendulum to rest hanging down.
#pragma once

#include <cstdint>
#include <memory>
#include <random>

#include "lnt/core/environment.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

// Pendulum-v1 constants.
struct PendulumParams {
  double max_speed = 8.0;   // Angular speed limit (rad/s).
  double max_torque = 2.0;  // Action bound.
  double dt = 0.05;         // Seconds per step.
  double g = 10.0;          // Gravity.
  double m = 1.0;           // Mass.
  double l = 1.0;           // Length.
};

// Observation (cos theta, sin theta, theta dot); action: one torque in [-2, 2];
// theta = 0 is upright. Forward reward -(theta^2 + 0.1 thetadot^2 + 0.001 u^2),
// in [-16.27, 0]. Reset reward -(phi^2 + 0.1 thetadot^2) / (pi^2 + 6.4), in
// [-1, 0], phi the angle from hanging down; reset_done when |phi| < 0.2 and
// |thetadot| < 0.5. Nothing is irreversible. Success: upright (|theta| < 0.2).
class Pendulum : public Environment {
 public:
  explicit Pendulum(PendulumParams params = {});

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(uint64_t seed, std::span<float> observation) override;
  StepResult step(const Action& action, std::span<float> observation) override;
  std::vector<double> save_state() const override { return {theta_, theta_dot_}; }
  void load_state(const std::vector<double>& state) override;

  // Set the state directly (tests).
  void set_state(double theta, double theta_dot, std::span<float> observation);
  // The angle from upright (radians) and seconds per step: what its view draws.
  double angle() const { return theta_; }
  double seconds_per_step() const { return params_.dt; }
  // Its view: the rod and its bob about the pivot, the phase as a bar (src/envs/pendulum_view.cpp).
  std::unique_ptr<View> view(int width, int height) const;

 private:
  void write_observation(std::span<float> observation) const;

  PendulumParams params_;
  Space observation_space_;
  Space action_space_;
  double theta_ = 0.0;
  double theta_dot_ = 0.0;
};

// An angle wrapped into [-pi, pi).
double wrap_angle(double angle);

// The registered task "pendulum".
EnvSpec pendulum_spec();

}  // namespace lnt
