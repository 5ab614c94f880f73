// hopper: observation, rewards, the healthy ranges and the fall.
#include "lnt/envs/mujoco/hopper.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

#include "lnt/envs/rewards.hpp"

namespace lnt {

// The MJCF text of hopper.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const hopper;
}

namespace {
constexpr double kHopperVelocityClip = 10.0;
}  // namespace

Hopper::Hopper(bool terminate_on_fall)
    : MujocoTask(Physics::from_xml(models::hopper, "hopper"), 4, velocity_clipped_box(11, 5, kHopperVelocityClip),
                 Space::box(3, -1.0f, 1.0f)),
      terminate_on_fall_(terminate_on_fall) {}

bool Hopper::healthy(std::span<const double> qpos, std::span<const double> qvel) {
  if (!(qpos[1] > kHealthyHeight) || !(std::abs(qpos[2]) < kHealthyPitch)) return false;
  for (size_t i = 2; i < qpos.size(); ++i)
    if (!(std::abs(qpos[i]) < kHealthyState)) return false;
  for (double v : qvel)
    if (!(std::abs(v) < kHealthyState)) return false;
  return true;
}

double Hopper::forward_reward(bool healthy, double dx, double seconds, std::span<const double> control) {
  double effort = 0.0;
  for (double a : control) effort += a * a;
  return (healthy ? 1.0 : 0.0) + dx / seconds - kControlCost * effort;
}

double Hopper::reset_score(bool healthy, double x_velocity) {
  return healthy ? 0.8 + 0.2 * clip(1.0 - std::abs(x_velocity), 0.0, 1.0) : 0.0;
}

void Hopper::place_initial_state(std::mt19937_64& rng) {
  perturb_initial_state(rng, 0.005, 0.005, VelocityNoise::uniform);  // Gymnasium's Hopper: uniform for both
}

void Hopper::write_observation(std::span<float> o) const {
  const mjData* d = physics().data();
  for (int i = 1; i < 6; ++i) o[static_cast<size_t>(i - 1)] = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < 6; ++i)
    o[static_cast<size_t>(5 + i)] = static_cast<float>(clip(d->qvel[i], -kHopperVelocityClip, kHopperVelocityClip));
}

StepResult Hopper::evaluate(std::span<const double> control) const {
  const mjData* d = physics().data();
  const int nq = physics().model()->nq, nv = physics().model()->nv;
  const bool is_healthy = healthy({d->qpos, static_cast<size_t>(nq)}, {d->qvel, static_cast<size_t>(nv)});
  StepResult r;
  r.reward = forward_reward(is_healthy, d->qpos[0] - previous_qpos()[0], control_timestep(), control);
  const double score = reset_score(is_healthy, d->qvel[0]);
  r.reset_reward = score - 1.0;
  r.reset_done = is_healthy && std::abs(d->qvel[0]) < kRestSpeed;
  r.irreversible = !is_healthy;
  r.cost = is_healthy ? 0.0 : 1.0;  // fallen: height and pitch are observed
  r.terminated = terminate_on_fall_ && !is_healthy;
  return r;
}

EnvSpec hopper_spec() {
  EnvSpec spec = mujoco_task_spec<Hopper>(
      "hopper", "Hopper on a flat floor, as Gymnasium's Hopper-v4; leaving the healthy ranges is a fall",
      {"locomotion", "fall-ends-episode"}, 1000);
  spec.make = [](const EnvConfig& c) -> std::unique_ptr<Environment> {
    return std::make_unique<Hopper>(c.terminate_on_fall);
  };
  spec.defines_success = false;
  spec.reward_low = -1e300;  // unbounded, as Gymnasium's
  spec.reward_high = 1e300;
  spec.reset_rewards = {ResetRewardSpec{"", -1.0, -0.3}};
  spec.scripted_fall = fall_by_displacing(2, 1.0, 50);          // tipped over by 1 rad: it falls and lies
  spec.scripted_goal = scripted_state({{0, 3.0}}, {{0, 2.0}});  // upright, moving on at 2 m/s
  return spec;
}

const std::vector<std::string>& Hopper::state_variable_names() const {
  static const std::vector<std::string> names{"x", "x_velocity", "height", "pitch"};
  return names;
}

void Hopper::state_variables(std::span<double> v) const {
  const mjData* d = physics().data();
  v[0] = d->qpos[0];
  v[1] = d->qvel[0];
  v[2] = d->qpos[1];
  v[3] = d->qpos[2];
}

}  // namespace lnt
