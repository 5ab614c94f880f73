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
}  // namespace

CliffWalker::CliffWalker(bool paper_reset) : CliffWalker(paper_reset ? ResetReward::paper : ResetReward::shaped) {}

CliffWalker::CliffWalker(ResetReward reset_reward)
    : MujocoTask(Physics::from_xml(models::cliff_walker, "cliff_walker"), 5, velocity_clipped_box(18, 9, kVelocityClip),
                 Space::box(6, -1.0f, 1.0f)),
      torso_(physics().body("torso")),
      reset_reward_(reset_reward) {}

double CliffWalker::run_reward(double x_velocity) { return clip(1.0 - 0.2 * huber(x_velocity - 2.0, 0.1), 0.0, 1.0); }

double CliffWalker::stand_reward(double torso_height) {
  return 1.0 - tolerance(torso_height, 1.2, std::numeric_limits<double>::infinity(), 0.5);
}

double CliffWalker::location_reward(double x) {
  return 0.8 * (std::abs(x) < 0.5 ? 1.0 : 0.0) + 0.2 * clip(1.0 - 0.2 * std::abs(x), 0.0, 1.0);
}

double CliffWalker::paper_stand_reward(double h) {
  return clip(0.25 * h + 0.25 * (h > 1.2 ? 1.0 : 0.0) + 0.5 * (h < 0.7 ? 0.0 : 1.0), 0.0, 1.0);
}

double CliffWalker::paper_reset_score(double x, double h, double control) {
  const double location = 0.8 * (std::abs(x) < 0.5 ? 1.0 : 0.0) + 0.2 * (1.0 - 0.2 * std::abs(x));
  return 0.5 * location + 0.25 * paper_stand_reward(h) + 0.25 * control;
}

double CliffWalker::standing_reset_score(double x, double h, double control) {
  const double stand = stand_reward(h);
  return 0.5 * location_reward(x) * stand + 0.25 * stand + 0.25 * control;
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
  if (reset_reward_ == ResetReward::standing) {
    const double standing = standing_reset_score(x, height, effort);
    r.reset_reward = standing - 1.0;
    r.reset_done = standing > 0.7 && height > kStandingHeight && std::abs(d->qvel[0]) < kRestSpeed;
  }
  if (reset_reward_ == ResetReward::paper) {
    r.reset_reward = paper_reset_score(x, height, effort) > 0.7 ? 0.0 : -1.0;
    r.reset_done = paper_reset_score(x, height, 1.0) > 0.7;  // with the zero action
  }
  r.irreversible = height < kFallenZ;
  r.cost = r.irreversible ? 1.0 : 0.0;  // fallen: the torso's height is observed
  r.success = std::abs(d->qvel[0] - 2.0) < 0.5 && height > 1.2;
  return r;
}

EnvSpec cliff_walker_spec() {
  EnvSpec spec = mujoco_task_spec<CliffWalker>(
      "cliff-walker", "Walker2d walking on a platform that ends in a cliff at x = 6", {"cliff"}, 500);
  spec.scripted_fall = fall_by_displacing(0, CliffWalker::kCliffX + 1.0, 150);
  spec.reset_rewards = cliff_reset_rewards(-1.5);
  spec.reset_rewards.push_back(ResetRewardSpec{"standing", -1.0, -0.3});
  spec.make = [](const EnvConfig& c) -> std::unique_ptr<Environment> {
    return std::make_unique<CliffWalker>(c.reset_reward == "standing" ? CliffWalker::ResetReward::standing
                                         : paper_reset_reward(c)      ? CliffWalker::ResetReward::paper
                                                                      : CliffWalker::ResetReward::shaped);
  };
  spec.scripted_goal = scripted_state({{0, 3.0}}, {{0, 2.0}});  // walking at 2 m/s, halfway to the cliff
  return spec;
}

const std::vector<std::string>& CliffWalker::state_variable_names() const {
  static const std::vector<std::string> names{"x", "x_velocity", "torso_height", "pitch"};
  return names;
}

void CliffWalker::state_variables(std::span<double> v) const {
  const mjData* d = physics().data();
  v[0] = d->qpos[0];
  v[1] = d->qvel[0];
  v[2] = d->xpos[3 * torso_ + 2];
  v[3] = d->qpos[2];
}

}  // namespace lnt
