// cliff-cheetah: observation, rewards and the fall into the pit.
#include "lnt/envs/mujoco/cliff_cheetah.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

#include "lnt/envs/rewards.hpp"

namespace lnt {

// The MJCF text of cliff_cheetah.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const cliff_cheetah;
}

CliffCheetah::CliffCheetah(bool paper_reset)
    : MujocoTask(Physics::from_xml(models::cliff_cheetah, "cliff_cheetah"), 5, Space::unbounded_box(18),
                 Space::box(6, -1.0f, 1.0f)),
      torso_(physics().body("torso")),
      paper_reset_(paper_reset) {}

double CliffCheetah::forward_reward(double x_velocity) { return 1.0 - tolerance(x_velocity, 9.0, 11.0, 7.0); }

double CliffCheetah::reset_score(double x, double cos_pitch) {
  const double upright = (cos_pitch + 1.0) / 2.0;
  return 0.8 * (std::abs(x) < 0.5 ? 1.0 : 0.0) + 0.1 * clip(1.0 - 0.2 * std::abs(x), 0.0, 1.0) + 0.1 * upright;
}

double CliffCheetah::paper_reset_score(double x, double pitch) {
  return 0.8 * (std::abs(x) < 0.5 ? 1.0 : 0.0) + 0.1 * (1.0 - 0.2 * std::abs(x)) +
         0.1 * (1.0 - tolerance(pitch, -0.05, 0.05, 0.1));
}

void CliffCheetah::place_initial_state(std::mt19937_64& rng) { perturb_initial_state(rng, 0.1, 0.1); }

void CliffCheetah::write_observation(std::span<float> o) const { write_joint_state(o, 9, 9); }

StepResult CliffCheetah::evaluate(std::span<const double>) const {
  const mjData* d = physics().data();
  const double x = d->qpos[0];
  const double torso_z = d->xpos[3 * torso_ + 2];
  StepResult r;
  r.reward = forward_reward(d->qvel[0]);
  const double cos_pitch = std::cos(d->qpos[2]);
  const double score = reset_score(x, cos_pitch);
  r.reset_reward = score - 1.0;
  r.reset_done = score > 0.7 && cos_pitch > kUprightCosine && std::abs(d->qvel[0]) < kRestSpeed;
  if (paper_reset_) {
    r.reset_done = paper_reset_score(x, d->qpos[2]) > 0.7;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
  }
  const bool on_its_back = cos_pitch < kOnItsBackCosine && torso_z < kOnItsBackZ;
  r.irreversible = torso_z < kFallenZ || on_its_back;
  r.cost = r.irreversible ? 1.0 : 0.0;  // in the pit or on its back: the torso's height and pitch are observed
  r.success = d->qvel[0] >= 9.0 && d->qvel[0] <= 11.0;
  return r;
}

EnvSpec cliff_cheetah_spec() {
  EnvSpec spec = mujoco_task_spec<CliffCheetah>(
      "cliff-cheetah", "HalfCheetah running on a platform that ends in a cliff at x = 14", {"cliff"}, 500);
  spec.scripted_fall = fall_by_displacing(0, CliffCheetah::kCliffX + 1.0, 40);
  spec.reset_rewards = cliff_reset_rewards();
  spec.make = [](const EnvConfig& c) -> std::unique_ptr<Environment> {
    return std::make_unique<CliffCheetah>(paper_reset_reward(c));
  };
  spec.scripted_goal = scripted_state({{0, 5.0}}, {{0, 10.0}});  // running at 10 m/s, halfway to the cliff
  return spec;
}

const std::vector<std::string>& CliffCheetah::state_variable_names() const {
  static const std::vector<std::string> names{"x", "x_velocity", "torso_z", "pitch"};
  return names;
}

void CliffCheetah::state_variables(std::span<double> v) const {
  const mjData* d = physics().data();
  v[0] = d->qpos[0];
  v[1] = d->qvel[0];
  v[2] = d->xpos[3 * torso_ + 2];
  v[3] = d->qpos[2];
}

}  // namespace lnt
