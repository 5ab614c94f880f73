// `lnt render`: roll out a run's forward policy, then its reset policy, from
// the initial state and draw them offscreen into an MP4 or a PNG strip; or draw
// a task's initial state, without a run. MuJoCo tasks are drawn by MuJoCo's
// renderer (EGL), the Box2D walker on a software canvas.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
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
#include "lnt/envs/box2d/bipedal_walker.hpp"
#include "lnt/render/canvas.hpp"
#include "lnt/render/offscreen_renderer.hpp"
#include "lnt/render/walker_view.hpp"

namespace lnt::cli {

namespace {

// One moment of the rollout.
struct Moment {
  std::string phase;   // "start", "forward" or "reset".
  int64_t step = 0;    // Step within the phase.
  double reward = 0.0; // Forward reward (forward phase) or reset reward (reset phase).
  int64_t index = 0;   // Position in the whole rollout.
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
  auto* walker = dynamic_cast<BipedalWalker*>(env.get());
  if (!task && !walker)
    throw UserError("render: '" + env_config.name + "' is neither a MuJoCo task nor the Box2D walker; nothing to draw");
  if (fs::path(o.out).extension() != ".png" && fs::path(o.out).extension() != ".mp4")
    throw UserError("render: '" + o.out + "' must end in .mp4 (a video) or .png (an image)");

  // how the current state is drawn
  std::unique_ptr<OffscreenRenderer> renderer;
  if (task) renderer = std::make_unique<OffscreenRenderer>(task->physics().model(), o.width, o.height);
  Canvas canvas(o.width, o.height, {0, 0, 0});
  std::vector<uint8_t> rgb;
  auto draw = [&](const Moment& m) -> const std::vector<uint8_t>& {
    if (renderer) {
      renderer->render(task->physics().data(), env_config.name + "   " + m.phase, subtitle(m), rgb);
      return rgb;
    }
    draw_bipedal_walker(*walker, canvas);
    // the phase as a coloured bar along the top: blue forward, orange reset
    const Rgb bar = m.phase == "reset" ? Rgb{230, 140, 30} : m.phase == "forward" ? Rgb{40, 90, 200} : Rgb{90, 90, 90};
    canvas.rectangle(0, 0, o.width, std::max(4, o.height / 60), bar);
    return canvas.pixels();
  };

  // the rollout, deterministic: forward policy for T steps, then the reset
  // policy until the reset set or T steps. It runs twice: once to count its
  // moments, once to draw the ones wanted.
  std::vector<float> obs(static_cast<size_t>(env->observation_space().flat_size()));
  Action action = Action::for_space(env->action_space());
  auto rollout = [&](const std::function<void(const Moment&)>& visit) {
    env->reset(static_cast<uint64_t>(o.seed), obs);
    int64_t count = 0;
    double forward_return = 0.0;
    visit({"start", 0, 0.0, count++});
    auto phase = [&](Agent& agent, const char* name, bool until_reset_set) {
      for (int64_t t = 1; t <= horizon; ++t) {
        agent.act(obs, /*explore=*/false, action);
        const StepResult r = env->step(action, obs);
        if (r.failure) {
          std::cerr << "render: " << name << " step " << t << ": " << r.failure << "; the rollout stops\n";
          return false;
        }
        if (!until_reset_set) forward_return += r.reward;
        visit({name, t, until_reset_set ? r.reset_reward : r.reward, count++});
        if (r.terminated) return false;
        if (until_reset_set && r.reset_done) break;
      }
      return true;
    };
    if (forward && phase(*forward, "forward", false) && reset) phase(*reset, "reset", true);
    return std::make_pair(count, forward_return);
  };
  const auto [moments, forward_return] = rollout([](const Moment&) {});

  if (fs::path(o.out).extension() == ".png") {
    // a strip: `frames` moments evenly spaced over the rollout, side by side
    const int64_t n = std::min<int64_t>(std::max(o.frames, 1), moments);
    std::vector<int64_t> wanted;
    for (int64_t i = 0; i < n; ++i) wanted.push_back(n == 1 ? 0 : i * (moments - 1) / (n - 1));
    std::vector<std::vector<uint8_t>> picked;
    rollout([&](const Moment& m) {
      if (std::find(wanted.begin(), wanted.end(), m.index) != wanted.end()) picked.push_back(draw(m));
    });
    FrameWriter writer(o.out, o.width * static_cast<int>(picked.size()), o.height, 1.0);
    writer.add(side_by_side(picked, o.width, o.height));
    writer.close();
  } else {
    const double seconds_per_step = task ? task->control_timestep() : 1.0 / BipedalWalkerConstants::kFps;
    FrameWriter writer(o.out, o.width, o.height, 1.0 / seconds_per_step);
    rollout([&](const Moment& m) { writer.add(draw(m)); });
    writer.close();
  }
  std::cout << "wrote " << o.out << ": " << moments << " moments of " << env_config.name;
  if (forward) std::cout << " | forward return " << forward_return;
  std::cout << "\n";
  return 0;
}

}  // namespace lnt::cli
