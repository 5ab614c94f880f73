// half-cheetah: observation and rewards of the flat-floor HalfCheetah.
#include "lnt/envs/mujoco/half_cheetah.hpp"

#include <mujoco/mujoco.h>

#include <cmath>

#include "lnt/envs/mujoco/cliff_cheetah.hpp"

namespace lnt {

// The MJCF text of half_cheetah.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const half_cheetah;
}

HalfCheetah::HalfCheetah()
    : MujocoTask(Physics::from_xml(models::half_cheetah, "half_cheetah"), 5, Space::unbounded_box(17),
                 Space::box(6, -1.0f, 1.0f)) {}

double HalfCheetah::forward_reward(double dx, double seconds, std::span<const double> control) {
  double effort = 0.0;
  for (double a : control) effort += a * a;
  return dx / seconds - kControlCost * effort;
}

void HalfCheetah::place_initial_state(std::mt19937_64& rng) { perturb_initial_state(rng, 0.1, 0.1); }

void HalfCheetah::write_observation(std::span<float> o) const {
  const mjData* d = physics().data();
  for (int i = 1; i < 9; ++i) o[static_cast<size_t>(i - 1)] = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < 9; ++i) o[static_cast<size_t>(8 + i)] = static_cast<float>(d->qvel[i]);
}

StepResult HalfCheetah::evaluate(std::span<const double> control) const {
  const mjData* d = physics().data();
  const double x = d->qpos[0];
  StepResult r;
  r.reward = forward_reward(x - previous_qpos()[0], control_timestep(), control);
  const double cos_pitch = std::cos(d->qpos[2]);
  const double score = CliffCheetah::reset_score(x, cos_pitch);
  r.reset_reward = score - 1.0;
  r.reset_done =
      score > 0.7 && cos_pitch > CliffCheetah::kUprightCosine && std::abs(d->qvel[0]) < CliffCheetah::kRestSpeed;
  return r;
}

EnvSpec half_cheetah_spec() {
  EnvSpec spec = mujoco_task_spec<HalfCheetah>(
      "half-cheetah", "HalfCheetah on a flat floor, as Gymnasium's HalfCheetah-v4 (reward: x velocity - 0.1 |a|^2)",
      {"locomotion"}, 1000);
  spec.reward_low = -1e300;  // unbounded, as Gymnasium's
  spec.reward_high = 1e300;
  spec.defines_success = false;
  spec.scripted_goal = scripted_state({{0, 5.0}}, {{0, 10.0}});  // running at 10 m/s
  return spec;
}

}  // namespace lnt
