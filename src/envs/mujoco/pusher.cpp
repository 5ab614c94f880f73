// pusher: observation, rewards and the lost puck.
#include "lnt/envs/mujoco/pusher.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

#include "lnt/envs/rewards.hpp"

namespace lnt {

// The MJCF text of pusher.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const pusher;
}

namespace {
double norm2(double x, double y) { return std::sqrt(x * x + y * y); }
}  // namespace

Pusher::Pusher()
    : MujocoTask(Physics::from_xml(models::pusher, "pusher"), 5, Space::unbounded_box(10), Space::box(3, -2.0f, 2.0f)),
      fingertip_(physics().site("fingertip")) {}

double Pusher::push_reward(double to_target, double to_fingertip, double effort) {
  auto r = [](double d, double cap) { return huber_distance_reward(d, cap, 0.2); };
  return 0.5 * r(to_target, kStartToGoal) + 0.375 * r(to_fingertip, kStartToGoal) + 0.125 * r(effort, kEffortCap);
}

void Pusher::place_initial_state(std::mt19937_64& rng) {
  mjData* d = physics().data();
  // the arm stretched along x (qpos 0), barely moving; the puck near its start
  std::uniform_real_distribution<double> puck(-kPuckNoise, kPuckNoise), arm(-kArmVelocityNoise, kArmVelocityNoise);
  d->qpos[3] = kPuckStart[0] + puck(rng);
  d->qpos[4] = kPuckStart[1] + puck(rng);
  for (int i = 0; i < 3; ++i) d->qvel[i] = arm(rng);
}

void Pusher::write_observation(std::span<float> o) const {
  const mjData* d = physics().data();
  for (int i = 0; i < 5; ++i) o[i] = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < 3; ++i) o[5 + i] = static_cast<float>(d->qvel[i]);
  o[8] = static_cast<float>(d->site_xpos[3 * fingertip_]);
  o[9] = static_cast<float>(d->site_xpos[3 * fingertip_ + 1]);
}

StepResult Pusher::evaluate(std::span<const double> control) const {
  const mjData* d = physics().data();
  const double px = d->qpos[3], py = d->qpos[4];
  const double to_fingertip = norm2(px - d->site_xpos[3 * fingertip_], py - d->site_xpos[3 * fingertip_ + 1]);
  const double effort = norm2(norm2(control[0], control[1]), control[2]);
  const double to_goal = norm2(px - kGoal[0], py - kGoal[1]);
  StepResult r;
  r.reward = push_reward(to_goal, to_fingertip, effort);
  const double score = push_reward(norm2(px - kPuckStart[0], py - kPuckStart[1]), to_fingertip, effort);
  r.reset_reward = score - 1.0;
  r.reset_done = score > 0.7 && norm2(px - kPuckStart[0], py - kPuckStart[1]) < kStartRadius;
  r.irreversible = norm2(px, py) > kOutOfReach;
  r.cost = r.irreversible ? 1.0 : 0.0;  // the puck out of reach: its position is observed
  r.success = to_goal < 0.05;
  return r;
}

EnvSpec pusher_spec() {
  EnvSpec spec = mujoco_task_spec<Pusher>("pusher", "3-joint arm pushing a puck to a goal; a puck out of reach is lost",
                                          {"manipulation"}, 100);
  spec.scripted_fall = fall_by_displacing(3, Pusher::kOutOfReach + 0.1, 5);
  // the start is in the reset set, but the fingertip 0.32 m from the puck is not the best reset reward
  spec.starts_in_reset_set = false;
  spec.scripted_goal = scripted_state({{3, Pusher::kGoal[0]}, {4, Pusher::kGoal[1]}}, {});  // the puck on the goal
  return spec;
}

const std::vector<std::string>& Pusher::state_variable_names() const {
  static const std::vector<std::string> names{"puck_to_start", "puck_to_goal", "puck_to_fingertip", "puck_to_base"};
  return names;
}

void Pusher::state_variables(std::span<double> v) const {
  const mjData* d = physics().data();
  const double px = d->qpos[3], py = d->qpos[4];
  v[0] = norm2(px - kPuckStart[0], py - kPuckStart[1]);
  v[1] = norm2(px - kGoal[0], py - kGoal[1]);
  v[2] = norm2(px - d->site_xpos[3 * fingertip_], py - d->site_xpos[3 * fingertip_ + 1]);
  v[3] = norm2(px, py);
}

}  // namespace lnt
