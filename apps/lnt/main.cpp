// The lnt command line: train, eval, envs, plot, sweep and demo.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>

#include <CLI/CLI.hpp>
#include <c10/util/Exception.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/agents/agent_factory.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/experiment/experiment.hpp"
#include "lnt/experiment/runtime.hpp"
#include "lnt/trainer/evaluation.hpp"

namespace {

constexpr int kUserErrorExit = 2;

int train(const std::string& config_path, std::vector<std::string> overrides, const std::string& resume,
          bool overwrite, bool progress, bool plots) {
  lnt::RunOptions options;
  options.overwrite = overwrite;
  options.progress = progress;
  options.plots = plots;
  lnt::RunResult result;
  if (!resume.empty()) {
    // with --resume every positional argument is an override
    if (!config_path.empty()) overrides.insert(overrides.begin(), config_path);
    result = lnt::resume_experiment(resume, overrides, options);
  } else {
    if (config_path.empty()) throw lnt::UserError("train needs a config file, or --resume RUN_DIR");
    result = lnt::run_experiment(lnt::load_config(config_path, overrides), options);
  }
  const auto& s = result.summary;
  std::cout << "run folder: " << result.folder.string() << "\n"
            << "status: " << s["status"].get<std::string>() << " | env steps " << s["counters"]["env_steps"]
            << " | episodes " << s["counters"]["episodes"] << " | hard resets " << s["counters"]["hard_resets"]
            << " | early aborts " << s["counters"]["early_aborts"] << " | final eval success "
            << s["final_eval"]["success_rate"] << "\n";
  if (s["status"] == "interrupted") return 128 + lnt::stop_signal();
  return result.ok ? 0 : 3;
}

int eval(const std::string& run_dir, int64_t episodes) {
  namespace fs = std::filesystem;
  const fs::path folder(run_dir);
  const fs::path checkpoint = folder / "checkpoints" / "forward.pt";
  if (!fs::exists(folder / "config.toml")) throw lnt::UserError("'" + run_dir + "' is not a run folder (no config.toml)");
  if (!fs::exists(checkpoint)) throw lnt::UserError("run folder '" + run_dir + "' has no checkpoint " + checkpoint.string());
  lnt::configure_runtime();
  const lnt::ExperimentConfig config = lnt::load_config((folder / "config.toml").string());
  auto env = lnt::make_environment(config.env);
  auto agent = lnt::make_agent(config.forward, env->observation_space(), env->action_space(), 0, "forward");
  agent->load(checkpoint.string());
  const lnt::EvalResult r = lnt::evaluate(*env, *agent, config.horizon(), episodes, 12345);
  std::cout << "deployed evaluation of " << run_dir << " over " << r.episodes << " episodes: mean return "
            << r.mean_return << ", success rate " << r.success_rate << ", irreversible rate " << r.irreversible_rate
            << "\n";
  return 0;
}

int envs() {
  auto joined = [](const lnt::EnvSpec& spec) {
    std::string tags;
    for (const auto& t : spec.tags) tags += (tags.empty() ? "" : ",") + t;
    return tags;
  };
  size_t tags_width = 6;
  for (const lnt::EnvSpec& spec : lnt::EnvRegistry::global().all())
    tags_width = std::max(tags_width, joined(spec).size() + 2);
  const int tw = static_cast<int>(tags_width);
  std::cout << std::left << std::setw(26) << "name" << std::setw(10) << "obs" << std::setw(14) << "actions"
            << std::setw(9) << "horizon" << std::setw(tw) << "tags" << "description\n";
  for (const lnt::EnvSpec& spec : lnt::EnvRegistry::global().all()) {
    auto env = spec.make(lnt::EnvConfig{spec.name, 0, {}, {}});
    std::cout << std::setw(26) << spec.name << std::setw(10) << env->observation_space().describe()
              << std::setw(14) << env->action_space().describe() << std::setw(9) << spec.default_horizon
              << std::setw(tw) << joined(spec) << spec.description << "\n";
  }
  return 0;
}

int plot(const std::vector<std::string>& run_dirs, const std::string& out) {
  for (const auto& d : run_dirs)
    if (!std::filesystem::exists(std::filesystem::path(d) / "progress.csv"))
      throw lnt::UserError("'" + d + "' is not a run folder (no progress.csv)");
  std::vector<std::string> args = run_dirs;
  if (!out.empty()) args.insert(args.end(), {"--out", out});
  const int rc = lnt::run_plot_script(args, std::cerr);
  if (rc < 0) throw lnt::UserError("cannot run the plot script: python3 with matplotlib is needed (scripts/setup.sh)");
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lnt: Leave No Trace, safe and reset-free reinforcement learning"};
  app.require_subcommand(1);

  std::string config_path, run_dir, out;
  std::vector<std::string> overrides, run_dirs;
  bool overwrite = false, no_progress = false, no_plots = false;
  int64_t episodes = 10;
  lnt::cli::SweepOptions sweep, demo;
  demo.out = "runs/demo";

  auto* train_cmd = app.add_subcommand("train", "train from a TOML config, with key=value overrides");
  std::string resume;
  train_cmd->add_option("config", config_path, "config file (TOML)");
  train_cmd->add_option("--resume", resume, "continue the run in this folder from its last checkpoint");
  train_cmd->add_option("overrides", overrides, "section.key=value overrides");
  train_cmd->add_flag("--overwrite", overwrite, "reuse a run folder that already holds a run");
  train_cmd->add_flag("--no-progress", no_progress, "no progress lines");
  train_cmd->add_flag("--no-plots", no_plots, "do not write plots at the end");

  auto* eval_cmd = app.add_subcommand("eval", "deployed evaluation of a run's forward policy");
  eval_cmd->add_option("run_dir", run_dir, "run folder")->required();
  eval_cmd->add_option("--episodes", episodes, "evaluation episodes")->check(CLI::Range(int64_t{1}, int64_t{1000000}));

  app.add_subcommand("envs", "list the registered environments");

  auto* plot_cmd = app.add_subcommand("plot", "plot one run folder, or compare several");
  plot_cmd->add_option("run_dirs", run_dirs, "run folders")->required();
  plot_cmd->add_option("--out", out, "folder of the comparison plots (several runs)");

  auto add_sweep_options = [](CLI::App* cmd, lnt::cli::SweepOptions& o) {
    cmd->add_option("--seeds", o.seeds, "seeds per config")->check(CLI::Range(1, 1000));
    cmd->add_option("--jobs", o.jobs, "runs at once")->check(CLI::Range(1, 64));
    cmd->add_option("--out", o.out, "output folder")->capture_default_str();
    cmd->add_option("--set", o.overrides, "section.key=value applied to every run");
    cmd->add_flag("--overwrite", o.overwrite, "reuse run folders that already hold runs");
  };
  lnt::cli::BenchOptions bench;
  auto* bench_cmd = app.add_subcommand("bench", "learner throughput: SAC and TD3 updates/s, both agents at once, GEMM");
  bench_cmd->add_option("--obs", bench.observations, "observation size")->check(CLI::Range(int64_t{1}, int64_t{4096}));
  bench_cmd->add_option("--act", bench.actions, "action size")->check(CLI::Range(int64_t{1}, int64_t{256}));
  bench_cmd->add_option("--seconds", bench.seconds, "seconds per figure")->check(CLI::Range(0.1, 600.0));
  bench_cmd->add_flag("--python", bench.python, "also time the PyTorch reference (needs python3-torch)");
  bench_cmd->add_option("--json", bench.json_out, "write the figures to this file");
  bench_cmd->add_flag("--mujoco", bench.mujoco, "instead: MuJoCo tasks' simulation speed vs mujoco-testspeed");
  lnt::cli::RenderOptions render;
  auto* render_cmd = app.add_subcommand("render", "draw a run's forward and reset policies (MP4 or PNG strip), or a task");
  render_cmd->add_option("run_dir", render.run_dir, "run folder");
  render_cmd->add_option("--env", render.env, "draw this task's initial state instead of a run");
  render_cmd->add_option("--checkpoint", render.checkpoint, "checkpoint folder (default RUN_DIR/checkpoints)");
  render_cmd->add_option("--out", render.out, "output file: .mp4 video or .png strip")->required();
  render_cmd->add_option("--frames", render.frames, "moments in a PNG strip")->check(CLI::Range(1, 64));
  render_cmd->add_option("--width", render.width, "frame width")->check(CLI::Range(16, 4096));
  render_cmd->add_option("--height", render.height, "frame height")->check(CLI::Range(16, 4096));
  render_cmd->add_option("--steps", render.steps, "steps per phase (default: the run's T)")
      ->check(CLI::Range(int64_t{1}, int64_t{100000}));
  render_cmd->add_option("--seed", render.seed, "seed of the initial state");
  auto* sweep_cmd = app.add_subcommand("sweep", "run configs over seeds and compare them");
  sweep_cmd->add_option("configs", sweep.configs, "config files")->required();
  add_sweep_options(sweep_cmd, sweep);
  auto* demo_cmd = app.add_subcommand("demo", "LNT, status quo and forward-only on the 4x4 gridworld, 3 seeds each");
  add_sweep_options(demo_cmd, demo);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUserErrorExit;
  }

  try {
    if (*train_cmd) {
      lnt::install_stop_handlers();
      return train(config_path, overrides, resume, overwrite, !no_progress, !no_plots);
    }
    if (*eval_cmd) return eval(run_dir, episodes);
    if (app.got_subcommand("envs")) return envs();
    if (*plot_cmd) return plot(run_dirs, out);
    if (*sweep_cmd) return lnt::cli::run_sweep(sweep);
    if (*bench_cmd) return bench.mujoco ? lnt::cli::run_mujoco_bench(bench) : lnt::cli::run_bench(bench);
    if (*render_cmd) return lnt::cli::run_render(render);
    if (*demo_cmd) {
      const std::string dir = lnt::cli::bundled_config_dir();
      demo.configs = {dir + "/gridworld4x4-lnt.toml", dir + "/gridworld4x4-status_quo.toml",
                      dir + "/gridworld4x4-forward_only.toml"};
      return lnt::cli::run_sweep(demo);
    }
  } catch (const lnt::UserError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kUserErrorExit;
  } catch (const c10::Error& e) {
    // libtorch's own message, without its backtrace
    const std::string what = e.what_without_backtrace();
    std::cerr << "error: " << what.substr(0, what.find('\n')) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory; are buffer_size, hidden or ensemble_size too large for this machine?\n";
    return kUserErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
