// `lnt render`: roll out a run's forward policy, then its reset policy, from
// the initial state and draw them offscreen into an MP4 or a PNG strip; or draw
// a task's initial state, without a run. Each task says how it is drawn in its
// EnvSpec::view (MuJoCo's renderer, or a software canvas for the walker).
#include <algorithm>
#include <filesystem>
#include <functional>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/render/canvas.hpp"
#include "lnt/render/offscreen_renderer.hpp"
#include "lnt/render/view.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/run/trained_run.hpp"
#include "subcommand.hpp"

namespace lnt::cli {

namespace fs = std::filesystem;

namespace {

// One moment of the rollout.
struct Moment {
  std::string phase;    // "start", "forward" or "reset".
  int64_t step = 0;     // Step within the phase.
  double reward = 0.0;  // Forward reward (forward phase) or reset reward (reset phase).
  int64_t index = 0;    // Position in the whole rollout.
};

std::string subtitle(const Moment& m) {
  std::ostringstream s;
  s << "step " << m.step << "   reward " << std::fixed << std::setprecision(2) << m.reward;
  return s.str();
}

// What is drawn: a task, and the policies of a run if one is given.
struct Scene {
  EnvConfig env_config;
  int64_t horizon = 0;  // Steps per phase; 0: the initial state only.
  std::unique_ptr<Agent> forward, reset;
};

// The task of --env, or a run folder's task and policies from its checkpoint.
Scene load_scene(const RenderOptions& o) {
  Scene scene;
  if (!o.env.empty()) {
    scene.env_config.name = o.env;
    return scene;
  }
  TrainedRun run = load_trained_run(o.run_dir, o.checkpoint);
  scene.env_config = run.config.env;
  scene.horizon = o.steps > 0 ? o.steps : run.config.env.horizon;
  scene.forward = std::move(run.forward);
  scene.reset = std::move(run.reset);
  return scene;
}

// The rollout, deterministic: forward policy for T steps, then the reset
// policy until the reset set or T steps. `visit` sees every moment; returns
// their number and the forward return.
std::pair<int64_t, double> roll_out(Environment& env, Scene& scene, uint64_t seed,
                                    const std::function<void(const Moment&)>& visit) {
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  Action action = Action::for_space(env.action_space());
  env.reset(seed, obs);
  int64_t count = 0;
  double forward_return = 0.0;
  visit({"start", 0, 0.0, count++});
  auto phase = [&](Agent& agent, const char* name, bool until_reset_set) {
    for (int64_t t = 1; t <= scene.horizon; ++t) {
      agent.act(obs, /*explore=*/false, action);
      const StepResult r = env.step(action, obs);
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
  if (scene.forward && phase(*scene.forward, "forward", false) && scene.reset) phase(*scene.reset, "reset", true);
  return {count, forward_return};
}

// A strip: `frames` moments evenly spaced over the rollout, side by side.
void write_strip(const RenderOptions& o, int64_t moments,
                 const std::function<void(const std::function<void(const Moment&)>&)>& replay,
                 const std::function<const std::vector<uint8_t>&(const Moment&)>& draw) {
  const int64_t n = std::min<int64_t>(std::max(o.frames, 1), moments);
  std::vector<int64_t> wanted;
  for (int64_t i = 0; i < n; ++i) wanted.push_back(n == 1 ? 0 : i * (moments - 1) / (n - 1));
  std::vector<std::vector<uint8_t>> picked;
  replay([&](const Moment& m) {
    if (std::find(wanted.begin(), wanted.end(), m.index) != wanted.end()) picked.push_back(draw(m));
  });
  FrameWriter writer(o.out, o.width * static_cast<int>(picked.size()), o.height, 1.0);
  writer.add(side_by_side(picked, o.width, o.height));
  writer.close();
}

}  // namespace

int run_render(const RenderOptions& o) {
  configure_runtime();
  if (o.run_dir.empty() == o.env.empty()) throw UserError("render: give a run folder or --env NAME, not both");
  // drawing into a run folder makes render one of its writers
  std::optional<FolderLock> lock;
  if (!o.run_dir.empty()) {
    const fs::path folder = fs::weakly_canonical(o.run_dir),
                   out_dir = fs::weakly_canonical(fs::absolute(o.out)).parent_path();
    const auto [end, rest] = std::mismatch(folder.begin(), folder.end(), out_dir.begin(), out_dir.end());
    if (end == folder.end() && fs::exists(RunFolder(folder).config())) lock.emplace(folder, "lnt render");
  }
  Scene scene = load_scene(o);
  const EnvSpec& spec = check_env_config(scene.env_config);
  if (!spec.view)
    throw UserError("render: '" + spec.name +
                    "' does not say how it is drawn: give its EnvSpec a view, a function "
                    "(Environment&, width, height) -> std::unique_ptr<View> that draws the current state (a Canvas "
                    "does for a 2-D task; docs/environments.md)");
  const auto extension = fs::path(o.out).extension();
  if (extension != ".png" && extension != ".mp4")
    throw UserError("render: '" + o.out + "' must end in .mp4 (a video) or .png (an image)");

  auto env = make_environment(scene.env_config);
  const std::unique_ptr<View> view = spec.view(*env, o.width, o.height);
  auto draw = [&](const Moment& m) -> const std::vector<uint8_t>& {
    return view->draw({scene.env_config.name, m.phase, subtitle(m)});
  };
  // the rollout runs twice: once to count its moments, once to draw the ones wanted
  auto replay = [&](const std::function<void(const Moment&)>& visit) {
    return roll_out(*env, scene, static_cast<uint64_t>(o.seed), visit);
  };
  const auto [moments, forward_return] = replay([](const Moment&) {});
  if (extension == ".png") {
    write_strip(o, moments, replay, draw);
  } else {
    FrameWriter writer(o.out, o.width, o.height, 1.0 / view->seconds_per_step());
    replay([&](const Moment& m) { writer.add(draw(m)); });
    writer.close();
  }
  std::cout << "wrote " << o.out << ": ";
  // a moment is the start or a step after it
  const int64_t frames = extension == ".png" ? std::min<int64_t>(std::max(o.frames, 1), moments) : moments;
  if (extension == ".png")
    std::cout << frames << (frames == 1 ? " frame" : " frames") << " from the start and " << moments - 1
              << (moments == 2 ? " step" : " steps") << " of " << scene.env_config.name;
  else
    std::cout << moments << " frames, the start and " << moments - 1 << " steps, of " << scene.env_config.name;
  if (scene.forward) std::cout << " | forward return " << forward_return;
  std::cout << "\n";
  return 0;
}

namespace {

class RenderCommand : public Subcommand {
 public:
  explicit RenderCommand(CLI::App& app)
      : Subcommand(
            app.add_subcommand("render", "draw a run's forward and reset policies (MP4 or PNG strip), or a task")) {
    command_->add_option("run_dir", o_.run_dir, "run folder");
    command_->add_option("--env", o_.env, "draw this task's initial state instead of a run");
    command_->add_option("--checkpoint", o_.checkpoint, "checkpoint folder (default RUN_DIR/checkpoints)");
    command_->add_option("--out", o_.out, "output file: .mp4 video or .png strip")->required();
    command_->add_option("--frames", o_.frames, "moments in a PNG strip")->check(CLI::Range(1, 64));
    command_->add_option("--width", o_.width, "frame width")->check(CLI::Range(16, 4096));
    command_->add_option("--height", o_.height, "frame height")->check(CLI::Range(16, 4096));
    command_->add_option("--steps", o_.steps, "steps per phase (default: the run's T)")
        ->check(CLI::Range(int64_t{1}, int64_t{100000}));
    command_->add_option("--seed", o_.seed, "seed of the initial state");
  }
  int run() override { return run_render(o_); }
  std::string run_folder() const override { return o_.run_dir; }

 private:
  RenderOptions o_;
};

}  // namespace

std::unique_ptr<Subcommand> add_render(CLI::App& app) { return std::make_unique<RenderCommand>(app); }

}  // namespace lnt::cli
