// Pendulum dynamics and rewards (Gymnasium Pendulum-v1).
#include "lnt/envs/pendulum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lnt {

double wrap_angle(double angle) {
  const double two_pi = 2.0 * std::numbers::pi;
  return angle - two_pi * std::floor((angle + std::numbers::pi) / two_pi);
}

Pendulum::Pendulum(PendulumParams params) : params_(params) {
  observation_space_ = Space::box({-1.0f, -1.0f, -static_cast<float>(params.max_speed)},
                                  {1.0f, 1.0f, static_cast<float>(params.max_speed)});
  action_space_ = Space::box(1, -static_cast<float>(params.max_torque), static_cast<float>(params.max_torque));
}

void Pendulum::write_observation(std::span<float> o) const {
  o[0] = static_cast<float>(std::cos(theta_));
  o[1] = static_cast<float>(std::sin(theta_));
  o[2] = static_cast<float>(theta_dot_);
}

void Pendulum::reset(uint64_t seed, std::span<float> observation) {
  std::mt19937_64 rng(seed);
  theta_ = std::uniform_real_distribution<double>(-std::numbers::pi, std::numbers::pi)(rng);
  theta_dot_ = std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
  write_observation(observation);
}

void Pendulum::set_state(double theta, double theta_dot, std::span<float> observation) {
  theta_ = theta;
  theta_dot_ = theta_dot;
  write_observation(observation);
}

void Pendulum::load_state(const std::vector<double>& state) {
  if (state.size() != 2) throw std::invalid_argument("Pendulum::load_state: expected theta and theta dot");
  theta_ = state[0];
  theta_dot_ = state[1];
}

StepResult Pendulum::step(const Action& action, std::span<float> observation) {
  const PendulumParams& p = params_;
  const double u = std::clamp(static_cast<double>(action.values[0]), -p.max_torque, p.max_torque);
  // the reward is of the state before the step, as in Pendulum-v1
  const double angle = wrap_angle(theta_);
  StepResult r;
  r.reward = -(angle * angle + 0.1 * theta_dot_ * theta_dot_ + 0.001 * u * u);

  const double acceleration = 3.0 * p.g / (2.0 * p.l) * std::sin(theta_) + 3.0 / (p.m * p.l * p.l) * u;
  theta_dot_ = std::clamp(theta_dot_ + acceleration * p.dt, -p.max_speed, p.max_speed);
  theta_ += theta_dot_ * p.dt;
  write_observation(observation);

  // the reset task: at rest, hanging down
  const double from_bottom = wrap_angle(theta_ - std::numbers::pi);
  const double worst = std::numbers::pi * std::numbers::pi + 0.1 * p.max_speed * p.max_speed;
  r.reset_reward = -(from_bottom * from_bottom + 0.1 * theta_dot_ * theta_dot_) / worst;
  r.reset_done = std::abs(from_bottom) < 0.2 && std::abs(theta_dot_) < 0.5;
  r.success = std::abs(wrap_angle(theta_)) < 0.2;
  return r;
}

EnvSpec pendulum_spec() {
  EnvSpec spec;
  spec.name = "pendulum";
  spec.description = "classic swing-up (Pendulum-v1); the reset task comes to rest hanging down";
  spec.tags = {"classic", "continuous"};
  spec.default_horizon = 200;
  spec.reward_low = -16.2736044;
  spec.reward_high = 0.0;
  spec.starts_in_reset_set = false;  // it starts anywhere; the reset set is hanging down
  spec.make = [](const EnvConfig&) { return std::make_unique<Pendulum>(); };
  spec.view = [](Environment& env, int width, int height) { return static_cast<Pendulum&>(env).view(width, height); };
  return spec;
}

}  // namespace lnt
