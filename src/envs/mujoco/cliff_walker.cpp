// cliff-walker: observation, rewards and the fall into the pit.
#include "lnt/envs/mujoco/cliff_walker.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>

#include "lnt/envs/rewards.hpp"

namespace lnt {

// The MJCF text of cliff_walker.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const cliff_walker;
}

namespace {
constexpr double kVelocityClip = 10.0;

Space walker_observation_space() {
  Space space = Space::unbounded_box(18);
  for (int i = 9; i < 18; ++i) space.low[i] = -kVelocityClip, space.high[i] = kVelocityClip;
  return space;
}
}  // namespace

CliffWalker::CliffWalker()
    : MujocoTask(Physics::from_xml(models::cliff_walker, "cliff_walker"), 4, walker_observation_space(),
                 Space::box(6, -1.0f, 1.0f)),
      torso_(physics().body("torso")) {}

double CliffWalker::run_reward(double x_velocity) { return clip(1.0 - 0.2 * huber(x_velocity - 2.0, 0.1), 0.0, 1.0); }

double CliffWalker::stand_reward(double torso_height) {
  return 1.0 - tolerance(torso_height, 1.2, std::numeric_limits<double>::infinity(), 0.5);
}

double CliffWalker::location_reward(double x) {
  return 0.8 * (std::abs(x) < 0.5 ? 1.0 : 0.0) + 0.2 * clip(1.0 - 0.2 * std::abs(x), 0.0, 1.0);
}

void CliffWalker::place_initial_state(std::mt19937_64& rng) { perturb_initial_state(rng, 0.005, 0.005); }

void CliffWalker::write_observation(std::span<float> o) const { write_joint_state(o, 9, 9, kVelocityClip); }

StepResult CliffWalker::evaluate(std::span<const double> control) const {
  const mjData* d = physics().data();
  const double x = d->qpos[0];
  const double height = d->xpos[3 * torso_ + 2];
  const double stand = stand_reward(height), effort = control_reward(control);
  StepResult r;
  r.reward = 0.5 * run_reward(d->qvel[0]) + 0.25 * stand + 0.25 * effort;
  const double score = 0.5 * location_reward(x) + 0.25 * stand + 0.25 * effort;
  r.reset_reward = score - 1.0;
  r.reset_done = score > 0.7 && height > kStandingHeight && std::abs(d->qvel[0]) < kRestSpeed;
  r.irreversible = height < kFallenZ;
  r.cost = r.irreversible ? 1.0 : 0.0;  // fallen: the torso's height is observed
  r.success = std::abs(d->qvel[0] - 2.0) < 0.5 && height > 1.2;
  return r;
}

EnvSpec cliff_walker_spec() {
  EnvSpec spec = mujoco_task_spec<CliffWalker>(
      "cliff-walker", "Walker2d walking on a platform that ends in a cliff at x = 6", {"cliff"}, 500);
  spec.scripted_fall = fall_by_displacing(0, CliffWalker::kCliffX + 1.0, 150);
  return spec;
}

}  // namespace lnt
