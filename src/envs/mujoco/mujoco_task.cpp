// MujocoTask: stepping, seeding, failures and state shared by the MuJoCo tasks.
#include "lnt/envs/mujoco/mujoco_task.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <stdexcept>

#include "lnt/render/offscreen_renderer.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

MujocoTask::MujocoTask(Physics physics, int frame_skip, Space observation_space, Space action_space)
    : physics_(std::move(physics)),
      frame_skip_(frame_skip),
      observation_space_(std::move(observation_space)),
      action_space_(std::move(action_space)) {
  if (frame_skip_ < 1) throw std::invalid_argument("MujocoTask: frame_skip must be >= 1");
  if (action_space_.flat_size() != physics_.model()->nu)
    throw std::invalid_argument("MujocoTask: the action space does not match the model's actuators");
  control_.assign(static_cast<size_t>(physics_.model()->nu), 0.0);
  previous_qpos_.assign(static_cast<size_t>(physics_.model()->nq), 0.0);
}

double MujocoTask::control_timestep() const { return physics_.model()->opt.timestep * frame_skip_; }

void MujocoTask::reset(uint64_t seed, std::span<float> observation) {
  std::mt19937_64 rng(seed);
  physics_.reset();
  place_initial_state(rng);
  physics_.forward();
  write_observation(observation);
}

void MujocoTask::perturb_initial_state(std::mt19937_64& rng, double scale, double velocity_scale,
                                       VelocityNoise velocity_noise) {
  mjData* d = physics_.data();
  std::uniform_real_distribution<double> uniform(-scale, scale);
  std::normal_distribution<double> normal(0.0, velocity_scale);
  std::uniform_real_distribution<double> uniform_velocity(-velocity_scale, velocity_scale);
  for (int i = 0; i < physics_.model()->nq; ++i) d->qpos[i] += uniform(rng);
  for (int i = 0; i < physics_.model()->nv; ++i)
    d->qvel[i] += velocity_noise == VelocityNoise::normal ? normal(rng) : uniform_velocity(rng);
}

void MujocoTask::write_joint_state(std::span<float> o, int positions, int velocities, double velocity_clip) const {
  const mjData* d = physics_.data();
  for (int i = 0; i < positions; ++i) o[static_cast<size_t>(i)] = static_cast<float>(d->qpos[i]);
  for (int i = 0; i < velocities; ++i)
    o[static_cast<size_t>(positions + i)] = static_cast<float>(std::clamp(d->qvel[i], -velocity_clip, velocity_clip));
}

StepResult MujocoTask::step(const Action& action, std::span<float> observation) {
  for (size_t i = 0; i < control_.size(); ++i)
    control_[i] = std::clamp(static_cast<double>(action.values[i]), static_cast<double>(action_space_.low[i]),
                             static_cast<double>(action_space_.high[i]));
  std::copy(physics_.data()->qpos, physics_.data()->qpos + physics_.model()->nq, previous_qpos_.begin());
  const SimulationFailure failure = physics_.step(control_, frame_skip_);
  if (failure != SimulationFailure::none) {
    // the state cannot be trusted: report it, write a finite placeholder observation
    std::fill(observation.begin(), observation.end(), 0.0f);
    StepResult result;
    result.reset_reward = -1.0;
    result.failure = describe(failure);
    return result;
  }
  write_observation(observation);
  return evaluate(control_);
}

namespace {

// MuJoCo's picture of a task, the task and phase as its title.
class MujocoView : public View {
 public:
  MujocoView(MujocoTask& task, int width, int height) : task_(task), renderer_(task.physics().model(), width, height) {}
  const std::vector<uint8_t>& draw(const Caption& caption) override {
    renderer_.render(task_.physics().data(), caption.title + "   " + caption.phase, caption.subtitle, rgb_);
    return rgb_;
  }
  double seconds_per_step() const override { return task_.control_timestep(); }

 private:
  MujocoTask& task_;
  OffscreenRenderer renderer_;
  std::vector<uint8_t> rgb_;
};

}  // namespace

std::unique_ptr<View> MujocoTask::view(int width, int height) {
  return std::make_unique<MujocoView>(*this, width, height);
}

Space velocity_clipped_box(int64_t size, int64_t first_clipped, double clip) {
  Space space = Space::unbounded_box(size);
  for (int64_t i = first_clipped; i < size; ++i)
    space.low[static_cast<size_t>(i)] = static_cast<float>(-clip),
    space.high[static_cast<size_t>(i)] = static_cast<float>(clip);
  return space;
}

StepResult place_and_wait(MujocoTask& task, const std::vector<Coordinate>& qpos, const std::vector<Coordinate>& qvel,
                          int steps) {
  std::vector<float> obs(static_cast<size_t>(task.observation_space().flat_size()));
  task.reset(0, obs);
  for (const Coordinate& c : qpos) task.physics().data()->qpos[c.index] = c.value;
  for (const Coordinate& c : qvel) task.physics().data()->qvel[c.index] = c.value;
  task.physics().forward();
  Action idle = Action::for_space(task.action_space());
  StepResult last;
  for (int t = 0; t < steps; ++t) last = task.step(idle, obs);
  return last;
}

StepResult displace_and_wait(MujocoTask& task, int qpos_index, double value, int steps) {
  return place_and_wait(task, {{qpos_index, value}}, {}, steps);
}

}  // namespace lnt
