// The lnt command line, lnt::cli_main: a subcommand each for training, reading
// and comparing runs, listing what is registered, benchmarks and rendering.
// This file only parses the command line and maps errors to exit codes. The
// lnt binary is cli_main alone; a user's program that registers its own
// environments or algorithms first and then calls it is a complete lnt too.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <c10/util/Exception.h>

#include "commands.hpp"
#include "lnt/cli.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/run/folders.hpp"

namespace {

constexpr int kUserErrorExit = 2;

void add_sweep_options(CLI::App* cmd, lnt::cli::SweepOptions& o) {
  cmd->add_option("--seeds", o.seeds, "seeds per cell (default: the experiment's, or 3)")->check(CLI::Range(1, 1000));
  cmd->add_option("--jobs", o.jobs, "runs at once")->check(CLI::Range(1, 64));
  cmd->add_option("--out", o.out, "output folder (default: runs/sweep, or runs/NAME/TIER for an experiment)");
  // one value each, repeatable: `--set K=V CONFIG` leaves CONFIG to the configs
  cmd->add_option("--set", o.overrides, "section.key=value applied to every run (repeat)")->allow_extra_args(false);
  cmd->add_option("--grid", o.grid, "section.key=v1,v2,...: run every value (repeat for a grid)")
      ->allow_extra_args(false);
  cmd->add_flag("--overwrite", o.overwrite, "start every run again, even those finished");
}

// Command-line options made from a field list, each bound to its field:
// `--<prefix><key, with - for _>`, with the field's range and doc.
class FieldFlags : public lnt::FieldVisitor {
 public:
  FieldFlags(CLI::App* cmd, std::string prefix, std::string help) : cmd_(cmd), prefix_(prefix), help_(help) {}

  void integer(const char* key, int64_t& v, lnt::IntRange r, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc)->check(CLI::Range(r.min, r.max)));
  }
  void number(const char* key, double& v, lnt::RealRange, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void optional_number(const char* key, double& v, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void boolean(const char* key, bool& v, const char* doc) override { add(cmd_->add_flag(flag(key), v, help_ + doc)); }
  void string(const char* key, std::string& v, bool, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc));
  }
  void integer_list(const char* key, std::vector<int64_t>& v, lnt::IntRange, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc + " (repeat)")->allow_extra_args(false));
  }
  void string_list(const char* key, std::vector<std::string>& v, const char* doc) override {
    add(cmd_->add_option(flag(key), v, help_ + doc + " (repeat)")->allow_extra_args(false));
  }
  void choice_index(const char* key, size_t& index, const std::vector<std::string>& names, const char* doc) override {
    add(cmd_->add_option_function<std::string>(
                flag(key),
                [&index, names](const std::string& name) {
                  index = static_cast<size_t>(std::find(names.begin(), names.end(), name) - names.begin());
                },
                help_ + doc)
            ->check(CLI::IsMember(names)));
  }
  void require(bool, const char*, const std::string&) override {}

  // Whether any of the options was given.
  bool any() const {
    return std::any_of(options_.begin(), options_.end(), [](const CLI::Option* o) { return o->count() > 0; });
  }

 private:
  std::string flag(const char* key) const {
    std::string name = prefix_ + key;
    std::replace(name.begin(), name.end(), '_', '-');
    return name;
  }
  void add(CLI::Option* option) { options_.push_back(option); }

  CLI::App* cmd_;
  std::string prefix_, help_;
  std::vector<CLI::Option*> options_;
};

// Every subcommand's options, filled in by parsing.
struct Commands {
  lnt::cli::TrainOptions train;
  bool no_progress = false, no_plots = false;
  std::string run_dir, out, keys_section;
  std::vector<std::string> run_dirs, check_names, compare_metrics, baseline_tasks;
  int64_t baseline_episodes = 20, baseline_horizon = 0;
  std::string baseline_json;
  std::string compare_a, compare_b, compare_json;
  int64_t episodes = 10, check_steps = 10000;
  bool eval_json = false;
  bool markdown = false, keys_experiment = false;
  lnt::cli::SweepOptions sweep, demo;
  std::optional<FieldFlags> slurm;  // --slurm-*, from SlurmOptions::fields, bound to sweep.slurm.
  lnt::cli::BenchOptions bench;
  lnt::cli::RenderOptions render;
  CLI::App *train_cmd, *eval_cmd, *export_cmd, *envs_cmd, *keys_cmd, *metrics_cmd, *check_cmd, *plot_cmd, *bench_cmd, *render_cmd,
      *sweep_cmd, *demo_cmd, *compare_cmd, *baseline_cmd;

  explicit Commands(CLI::App& app) {
    train_cmd = app.add_subcommand("train", "train from a TOML config, with key=value overrides");
    train_cmd->add_option("config", train.config, "config file (TOML)");
    train_cmd->add_option("--resume", train.resume, "continue the run in this folder from its last checkpoint");
    train_cmd->add_flag("--resume-previous", train.resume_previous,
                        "with --resume: continue from the checkpoint before the last (when the last is damaged)");
    train_cmd->add_option("overrides", train.overrides, "section.key=value overrides");
    train_cmd->add_flag("--overwrite", train.overwrite, "reuse a run folder that already holds a run");
    train_cmd->add_flag("--no-progress", no_progress, "no progress lines");
    train_cmd->add_flag("--no-plots", no_plots, "do not write plots at the end");

    eval_cmd = app.add_subcommand("eval", "deployed evaluation of a run's forward policy");
    eval_cmd->add_option("run_dir", run_dir, "run folder")->required();
    eval_cmd->add_option("--episodes", episodes, "evaluation episodes")->check(CLI::Range(int64_t{1}, int64_t{1000000}));
    eval_cmd->add_flag("--json", eval_json, "print the deployed and the idle evaluation as JSON");

    export_cmd = app.add_subcommand("export", "a run's policies and abort test as ONNX models, for use outside lnt");
    export_cmd->add_option("run_dir", run_dir, "run folder")->required();
    export_cmd->add_option("--out", out, "folder of the export (default: RUN/export)");

    envs_cmd = app.add_subcommand("envs", "list the registered environments");
    keys_cmd = app.add_subcommand("keys", "every config key with its default, range and doc");
    keys_cmd->add_option("section", keys_section, "only this section: run, env, lnt, forward, reset or failure (with --experiment: experiment, tiers.NAME or slurm)");
    keys_cmd->add_flag("--markdown", markdown, "as the Markdown reference (docs/configuration.md)");
    keys_cmd->add_flag("--experiment", keys_experiment,
                       "the keys of experiment files instead ([experiment], [tiers.NAME], [slurm])");
    metrics_cmd = app.add_subcommand("metrics", "every metric an experiment file may name, with what it counts");
    metrics_cmd->add_flag("--markdown", markdown, "as the Markdown table of docs/experiments.md");
    check_cmd = app.add_subcommand("check-env", "run the conformance checks on registered environments");
    check_cmd->add_option("names", check_names, "environments (default: all)");
    check_cmd->add_option("--steps", check_steps, "random steps per reset reward")
        ->check(CLI::Range(int64_t{1}, int64_t{10000000}));

    baseline_cmd = app.add_subcommand("baseline", "deployed return of doing nothing (idle) and of random actions");
    baseline_cmd->add_option("tasks", baseline_tasks, "registered environments (default: all)");
    baseline_cmd->add_option("--episodes", baseline_episodes, "episodes per policy")
        ->check(CLI::Range(int64_t{1}, int64_t{1000000}));
    baseline_cmd->add_option("--horizon", baseline_horizon, "steps per episode (default: each task's)")
        ->check(CLI::Range(int64_t{1}, int64_t{1000000}));
    baseline_cmd->add_option("--json", baseline_json, "also write the figures to this JSON file");
    baseline_cmd->add_flag("--markdown", markdown, "as the Markdown table of docs/environments.md");

    plot_cmd = app.add_subcommand("plot", "plot one run folder, or compare several");
    plot_cmd->add_option("run_dirs", run_dirs, "run folders")->required();
    plot_cmd->add_option("--out", out, "where the plots go instead of each RUN/plots: one run's into OUT, several runs' into OUT/RUN with their comparison (needed with several runs)");

    bench_cmd = app.add_subcommand("bench", "learner throughput: SAC and TD3 updates/s, both agents at once, GEMM");
    bench_cmd->add_option("--obs", bench.observations, "observation size")->check(CLI::Range(int64_t{1}, int64_t{4096}));
    bench_cmd->add_option("--act", bench.actions, "action size")->check(CLI::Range(int64_t{1}, int64_t{256}));
    bench_cmd->add_option("--seconds", bench.seconds, "seconds per figure")->check(CLI::Range(0.1, 600.0));
    bench_cmd->add_flag("--python", bench.python, "also time the PyTorch reference (needs python3-torch)");
    bench_cmd->add_option("--hidden", bench.hidden, "hidden widths of actor and critics (e.g. 64,64)")
        ->delimiter(',')
        ->check(CLI::Range(int64_t{1}, int64_t{4096}));
    bench_cmd->add_option("--json", bench.json_out, "write the figures to this file (-: JSON on stdout, the lines on stderr)");
    bench_cmd->add_flag("--mujoco", bench.mujoco, "instead: MuJoCo tasks' simulation speed vs mujoco-testspeed");
    bench_cmd->add_option("--loop", bench.loop, "instead: time this config's training loop after its warm-up");
    bench_cmd->add_option("overrides", bench.overrides, "section.key=value overrides of the --loop config");

    render_cmd = app.add_subcommand("render", "draw a run's forward and reset policies (MP4 or PNG strip), or a task");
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

    sweep_cmd = app.add_subcommand("sweep", "run configs, or an experiment file's grid, over seeds and compare them");
    sweep_cmd->add_option("configs", sweep.configs, "config files, or one experiment file (experiments/*.toml)");
    sweep_cmd->add_option("--tier", sweep.tier, "budget tier of the experiment file (quick, local, paper, ...)");
    add_sweep_options(sweep_cmd, sweep);
    sweep_cmd->add_option("--backend", sweep.backend, "local: child processes here; slurm: one job array (sbatch)")
        ->check(CLI::IsMember({"local", "slurm"}));
    slurm.emplace(sweep_cmd, "--slurm-", "Slurm: ");
    sweep.slurm.fields(*slurm);
    sweep_cmd->add_option("--status", sweep.status, "instead: the state of each run of the sweep in this folder");
    sweep_cmd->add_option("--collect", sweep.collect, "instead: the table and figures of the sweep in this folder");
    sweep_cmd->add_option("--archive", sweep.archive,
                          "instead: copy the sweep in this folder, without checkpoints, --into a results folder");
    sweep_cmd->add_option("--into", sweep.into, "where --archive copies to (results/NAME): --collect rebuilds it there");
    sweep_cmd->add_option("--task", sweep.task, "instead: make run number N of the sweep in --out (a Slurm task)")
        ->check(CLI::Range(0, 10000000));
    compare_cmd = app.add_subcommand("compare", "two sets of runs: intervals over seeds and P(A better than B)");
    compare_cmd->add_option("a", compare_a, "runs A: a run folder, a folder of run folders, or a sweep's DIR/CELL")
        ->required();
    compare_cmd->add_option("b", compare_b, "runs B, the same way")->required();
    compare_cmd->add_option("--metric", compare_metrics, "compare this metric (repeat; default: the sweep table's)");
    compare_cmd->add_option("--json", compare_json, "also write the comparison to this JSON file");
    demo.out = "runs/demo";
    demo_cmd = app.add_subcommand("demo", "LNT, status quo and forward-only on the 4x4 gridworld, 3 seeds each");
    add_sweep_options(demo_cmd, demo);
    demo_cmd->get_option("--out")->description("output folder (default: runs/demo)");
  }

  // The folder whose recorded plugins the command needs: runs it resumes, evaluates, exports or renders,
  // a sweep's Slurm task; reading tables and status (--collect, --status, --archive) needs no code.
  std::string run_folder() const {
    if (*train_cmd) return train.resume;
    if (*eval_cmd || *export_cmd) return run_dir;
    if (*render_cmd) return render.run_dir;
    if (*sweep_cmd) return sweep.task >= 0 ? sweep.out : "";
    return "";
  }

  // Run the subcommand that was given.
  int run() {
    if (*train_cmd) {
      train.progress = !no_progress;
      train.plots = !no_plots;
      return lnt::cli::run_train(train);
    }
    if (*eval_cmd) return lnt::cli::run_eval(run_dir, episodes, eval_json);
    if (*export_cmd) return lnt::cli::run_export(run_dir, out);
    if (*envs_cmd) return lnt::cli::run_envs();
    if (*keys_cmd) return lnt::cli::run_keys(keys_section, markdown, keys_experiment);
    if (*metrics_cmd) return lnt::cli::run_metrics_list(markdown);
    if (*check_cmd) return lnt::cli::run_check_env(check_names, check_steps);
    if (*plot_cmd) return lnt::cli::run_plot(run_dirs, out);
    if (*baseline_cmd) return lnt::cli::run_baseline(baseline_tasks, baseline_episodes, baseline_horizon, markdown, baseline_json);
    if (*sweep_cmd) {
      if (slurm->any() && sweep.backend != "slurm") throw lnt::UserError("--slurm-* options need --backend slurm");
      return lnt::cli::run_sweep(sweep);
    }
    if (*bench_cmd) {
      if (!bench.loop.empty()) return lnt::cli::run_loop_bench(bench);
      return bench.mujoco ? lnt::cli::run_mujoco_bench(bench) : lnt::cli::run_bench(bench);
    }
    if (*render_cmd) return lnt::cli::run_render(render);
    if (*compare_cmd) return lnt::cli::run_compare(compare_a, compare_b, compare_metrics, compare_json);
    if (*demo_cmd) {
      const std::string dir = lnt::cli::bundled_config_dir();
      demo.configs = {dir + "/gridworld4x4-lnt.toml", dir + "/gridworld4x4-status_quo.toml",
                      dir + "/gridworld4x4-forward_only.toml"};
      return lnt::cli::run_sweep(demo);
    }
    return 0;
  }
};

// Edits (insertions, deletions, substitutions) from a to b.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// "unknown command 'trian'; did you mean 'train'?" when the first word names no command.
std::optional<std::string> unknown_command(const CLI::App& app, const std::string& word) {
  std::string nearest;
  size_t best = 3;  // more edits than this is no suggestion
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (command->get_name() == word) return std::nullopt;
    names.push_back(command->get_name());
    if (const size_t d = edit_distance(word, command->get_name()); d < best) {
      best = d;
      nearest = command->get_name();
    }
  }
  std::string message = "unknown command '" + word + "'";
  if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return message + "\ncommands: " + list + " (lnt --help says what each does)";
}

// LNT_PLUGINS, then --plugin, then those a run folder recorded; LNT_PLUGINS is then set to
// them all, so that the processes this one starts (sweep runs, Slurm tasks) load them too.
void load_plugins(const std::vector<std::string>& given, const std::string& run_folder, bool trust) {
  lnt::load_plugins_from_environment();
  for (const std::string& path : given) lnt::load_plugin(path);
  if (trust) lnt::trust_recorded_plugins(true);
  // only a folder that holds a run (or a sweep) says which code it needs; the command names any other
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!run_folder.empty() && (fs::exists(lnt::RunFolder(run_folder).config(), ec) ||
                              lnt::SweepFolder(run_folder).holds_sweep()))
    lnt::load_recorded_plugins(run_folder);
  std::string list;
  for (const std::string& path : lnt::loaded_plugins()) list += (list.empty() ? "" : ":") + path;
  if (!list.empty()) setenv("LNT_PLUGINS", list.c_str(), 1);
}

}  // namespace

int lnt::cli_main(int argc, char** argv) {
  CLI::App app{"lnt: Leave No Trace, safe and reset-free reinforcement learning"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("lnt ") + LNT_VERSION);
  std::vector<std::string> plugins;
  app.add_option("--plugin", plugins,
                 "load this plugin first, a shared library defining LNT_PLUGIN (repeat; also LNT_PLUGINS=A.so:B.so)")
      ->allow_extra_args(false);
  bool trust_plugins = false;
  app.add_flag("--trust-plugins", trust_plugins,
               "load the plugins the run folder records (plugins.txt) without naming them: its code runs");
  Commands commands(app);
  if (argc > 1 && argv[1][0] != '-')
    if (const std::optional<std::string> message = unknown_command(app, argv[1])) {
      std::cerr << "error: " << *message << "\n";
      return kUserErrorExit;
    }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUserErrorExit;
  }

  try {
    load_plugins(plugins, commands.run_folder(), trust_plugins);
    return commands.run();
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
}
