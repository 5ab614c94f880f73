// `lnt render`: roll out a run's forward policy, then its reset policy, from
// the initial state and draw them offscreen into an MP4 or a PNG strip; or draw
// a task's initial state, without a run.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <mujoco/mujoco.h>

#include "commands.hpp"
#include "lnt/agents/agent_factory.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"
#include "lnt/experiment/runtime.hpp"
#include "lnt/render/offscreen_renderer.hpp"

namespace lnt::cli {

namespace {

// One recorded moment of the rollout.
struct Moment {
  std::vector<double> state;
  std::string phase;
  int64_t step = 0;
  double reward = 0.0;
};

std::string subtitle(const Moment& m) {
  std::ostringstream s;
  s << "step " << m.step << "   reward " << std::fixed << std::setprecision(2) << m.reward;
  return s.str();
}

}  // namespace

int run_render(const RenderOptions& o) {
  namespace fs = std::filesystem;
  configure_runtime();
  if (o.run_dir.empty() == o.env.empty()) throw UserError("render: give a run folder or --env NAME, not both");
  EnvConfig env_config;
  int64_t horizon = 0;
  std::unique_ptr<Agent> forward, reset;
  if (!o.env.empty()) {
    env_config.name = o.env;
    horizon = 0;  // the initial state only
  } else {
    const fs::path folder(o.run_dir);
    if (!fs::exists(folder / "config.toml")) throw UserError("'" + o.run_dir + "' is not a run folder (no config.toml)");
    const ExperimentConfig config = load_config((folder / "config.toml").string());
    env_config = config.env;
    horizon = o.steps > 0 ? o.steps : config.horizon();
    const fs::path checkpoints = o.checkpoint.empty() ? folder / "checkpoints" : fs::path(o.checkpoint);
    if (!fs::exists(checkpoints / "forward.pt"))
      throw UserError("render: no checkpoint " + (checkpoints / "forward.pt").string());
    auto probe = make_environment(env_config);
    forward = make_agent(config.forward, probe->observation_space(), probe->action_space(), 0, "forward");
    forward->load((checkpoints / "forward.pt").string());
    if (config.lnt.mode == Mode::lnt && fs::exists(checkpoints / "reset.pt")) {
      reset = make_agent(config.reset, probe->observation_space(), probe->action_space(), 0, "reset");
      reset->load((checkpoints / "reset.pt").string());
    }
  }
  auto env = make_environment(env_config);
  auto* task = dynamic_cast<MujocoTask*>(env.get());
  if (!task) throw UserError("render: '" + env_config.name + "' is not a MuJoCo task; lnt render draws MuJoCo tasks");

  // the rollout: forward policy for T steps, then the reset policy until the reset set or T steps
  std::vector<Moment> moments;
  std::vector<float> obs(static_cast<size_t>(env->observation_space().flat_size()));
  env->reset(static_cast<uint64_t>(o.seed), obs);
  moments.push_back({env->save_state(), "start", 0, 0.0});
  Action action = Action::for_space(env->action_space());
  StepResult result;
  auto run_phase = [&](Agent& agent, const char* name, bool until_reset_set) {
    for (int64_t t = 1; t <= horizon; ++t) {
      agent.act(obs, /*explore=*/false, action);
      result = env->step(action, obs);
      if (result.failure) {
        std::cerr << "render: " << name << " step " << t << ": " << result.failure << "; the rollout stops\n";
        return false;
      }
      moments.push_back({env->save_state(), name, t, until_reset_set ? result.reset_reward : result.reward});
      if (result.terminated) return false;
      if (until_reset_set && result.reset_done) break;
    }
    return true;
  };
  double forward_return = 0.0;
  if (forward && run_phase(*forward, "forward", false) && reset) run_phase(*reset, "reset", true);
  for (const auto& m : moments)
    if (m.phase == "forward") forward_return += m.reward;

  OffscreenRenderer renderer(task->physics().model(), o.width, o.height);
  std::vector<uint8_t> rgb;
  auto draw = [&](const Moment& m) {
    env->load_state(m.state);
    renderer.render(task->physics().data(), env_config.name + "   " + m.phase, subtitle(m), rgb);
    return rgb;
  };
  const std::string ext = fs::path(o.out).extension().string();
  if (ext == ".png") {
    // a strip: `frames` moments evenly spaced over the rollout, side by side
    const size_t n = std::min<size_t>(static_cast<size_t>(std::max(o.frames, 1)), moments.size());
    std::vector<std::vector<uint8_t>> picked;
    for (size_t i = 0; i < n; ++i) picked.push_back(draw(moments[n == 1 ? 0 : i * (moments.size() - 1) / (n - 1)]));
    FrameWriter writer(o.out, o.width * static_cast<int>(n), o.height, 1.0);
    writer.add(side_by_side(picked, o.width, o.height));
    writer.close();
  } else {
    FrameWriter writer(o.out, o.width, o.height, 1.0 / task->control_timestep());
    for (const auto& m : moments) writer.add(draw(m));
    writer.close();
  }
  std::cout << "wrote " << o.out << ": " << moments.size() << " moments of " << env_config.name;
  if (forward) std::cout << " | forward return " << forward_return;
  std::cout << "\n";
  return 0;
}

}  // namespace lnt::cli
