// `lnt train`, `lnt eval`, `lnt export` and `lnt plot`: making, reading and drawing one run folder.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/deploy/export.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/run/trained_run.hpp"
#include "lnt/trainer/evaluation.hpp"
#include "subcommand.hpp"

namespace lnt::cli {

namespace fs = std::filesystem;

namespace {

std::string fixed(double v, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << v;
  return out.str();
}

}  // namespace

std::string end_of_run_line(const RunSummary& s) {
  std::ostringstream line;
  line << "status: " << to_string(s.status) << " | env steps " << s.counters.env_steps << " | episodes "
       << s.counters.episodes << " | hard resets " << s.counters.hard_resets << " | early aborts "
       << s.counters.early_aborts << " | deployed return " << fixed(s.final_eval.mean_return, 1);
  if (s.idle_eval) line << " (idle " << fixed(s.idle_eval->mean_return, 1) << ")";
  const int64_t last_k = s.eval_trend ? std::min(s.eval_trend->last_k, s.eval_trend->evaluations) : 0;
  if (last_k > 1) line << ", last " << last_k << " evaluations " << fixed(s.eval_trend->last_k_return, 1);
  const EnvSpec* spec = EnvRegistry::global().find(s.env);
  if (!spec || spec->defines_success) {
    line << " | success " << fixed(s.final_eval.success_rate, 2);
    if (last_k > 1) line << ", last " << last_k << " " << fixed(s.eval_trend->last_k_success, 2);
  }
  return line.str();
}

int run_train(TrainOptions o) {
  install_stop_handlers();
  stop_when_parent_dies();
  RunOptions options;
  options.overwrite = o.overwrite;
  options.progress = o.progress;
  options.plots = o.plots;
  options.plots_when_stopped = o.plots_when_stopped;
  RunResult result;
  if (o.resume_previous && o.resume.empty()) throw UserError("--resume-previous needs --resume RUN_DIR");
  if (!o.resume.empty()) {
    // with --resume every positional argument is an override
    if (!o.config.empty()) o.overrides.insert(o.overrides.begin(), o.config);
    result = resume_run(o.resume, o.overrides, options,
                        o.resume_previous ? CheckpointGeneration::previous : CheckpointGeneration::latest);
  } else {
    if (o.config.empty()) throw UserError("train needs a config file, or --resume RUN_DIR");
    result = train_run(load_config(o.config, o.overrides), options);
  }
  const RunSummary& s = result.summary;
  std::cout << "run folder: " << result.folder.string() << "\n" << end_of_run_line(s) << "\n";
  // exit codes: 0 done, 1 a file could not be written, 2 bad input, 3 the run failed, 128+N signal N
  if (s.status == RunStatus::interrupted && stop_signal()) return 128 + stop_signal();
  if (s.status == RunStatus::failed) return 3;
  return result.ok ? 0 : 1;
}

int run_eval(const std::string& run_dir, int64_t episodes, bool json) {
  configure_runtime();
  TrainedRun run = load_trained_run(run_dir);
  const ExperimentConfig& config = run.config;
  Environment* env = run.env.get();
  Agent* agent = run.forward.get();
  // the episodes of the run's own deployed evaluations: the summary's final_eval again, for as many episodes
  const uint64_t seed = evaluation_seed(config.run.seed);
  const EvalResult r = evaluate(*env, *agent, config.env.horizon, episodes, seed);
  const EvalResult idle = idle_evaluation(*env, config.env.horizon, episodes, seed);
  if (json) {
    auto of = [](const EvalResult& e) {
      return nlohmann::json{{"episodes", e.episodes},
                            {"mean_return", e.mean_return},
                            {"success_rate", e.success_rate},
                            {"irreversible_rate", e.irreversible_rate}};
    };
    std::cout
        << nlohmann::json{{"run", run_dir}, {"env", config.env.name}, {"deployed", of(r)}, {"idle", of(idle)}}.dump(2)
        << "\n";
    return 0;
  }
  const EnvSpec* spec = EnvRegistry::global().find(config.env.name);
  const bool success = !spec || spec->defines_success;
  auto line = [success](const char* who, const EvalResult& e) {
    std::ostringstream out;
    out << who << ": mean return " << std::fixed << std::setprecision(1) << e.mean_return;
    if (success) out << ", success rate " << std::setprecision(2) << e.success_rate;
    out << ", irreversible rate " << std::setprecision(2) << e.irreversible_rate;
    return out.str();
  };
  std::cout << "deployed evaluation of " << run_dir << " over " << r.episodes << " episodes\n"
            << line("  deployed policy", r) << "\n"
            << line("  idle (zero action)", idle) << "\n";
  return 0;
}

int run_export(const std::string& run_dir, const std::string& out) {
  configure_runtime();
  const fs::path folder = out.empty() ? RunFolder(run_dir).exported() : fs::path(out);
  const auto files = export_run(run_dir, folder);
  std::cout << "exported " << run_dir << " into " << folder.string() << ":";
  for (const auto& f : files) std::cout << " " << f.filename().string();
  std::cout << "\n";
  return 0;
}

int run_plot(const std::vector<std::string>& run_dirs, const std::string& out) {
  for (const auto& d : run_dirs)
    if (!fs::exists(RunFolder(d).progress())) throw UserError("'" + d + "' is not a run folder (no progress.csv)");
  if (run_dirs.size() > 1 && out.empty())
    throw UserError("plot: several run folders need --out OUT, where their comparison goes");
  std::vector<std::string> args = run_dirs;
  if (!out.empty()) args.insert(args.end(), {"--out", out});
  const int rc = run_plot_script(args, std::cerr);
  if (rc < 0) throw UserError("cannot run the plot script: python3 with matplotlib is needed (scripts/setup.sh)");
  return rc;
}

// ----------------------------------------------------------------------------- the subcommands

namespace {

class TrainCommand : public Subcommand {
 public:
  explicit TrainCommand(CLI::App& app)
      : Subcommand(app.add_subcommand("train", "train from a TOML config, with key=value overrides")) {
    command_->add_option("config", o_.config, "config file (TOML)");
    command_->add_option("--resume", o_.resume, "continue the run in this folder from its last checkpoint");
    command_->add_flag("--resume-previous", o_.resume_previous,
                       "with --resume: continue from the checkpoint before the last (when the last is damaged)");
    command_->add_option("overrides", o_.overrides, "section.key=value overrides");
    command_->add_flag("--overwrite", o_.overwrite, "reuse a run folder that already holds a run");
    command_->add_flag("--no-progress", no_progress_, "no progress lines");
    command_->add_flag("--no-plots", no_plots_, "do not write plots at the end");
  }
  int run() override {
    o_.progress = !no_progress_;
    o_.plots = !no_plots_;
    return run_train(o_);
  }
  std::string run_folder() const override { return o_.resume; }

 private:
  TrainOptions o_;
  bool no_progress_ = false, no_plots_ = false;
};

class EvalCommand : public Subcommand {
 public:
  explicit EvalCommand(CLI::App& app)
      : Subcommand(app.add_subcommand("eval", "deployed evaluation of a run's forward policy")) {
    command_->add_option("run_dir", run_dir_, "run folder")->required();
    command_->add_option("--episodes", episodes_, "evaluation episodes")
        ->check(CLI::Range(int64_t{1}, int64_t{1000000}));
    command_->add_flag("--json", json_, "print the deployed and the idle evaluation as JSON");
  }
  int run() override { return run_eval(run_dir_, episodes_, json_); }
  std::string run_folder() const override { return run_dir_; }

 private:
  std::string run_dir_;
  int64_t episodes_ = 10;
  bool json_ = false;
};

class ExportCommand : public Subcommand {
 public:
  explicit ExportCommand(CLI::App& app)
      : Subcommand(
            app.add_subcommand("export", "a run's policies and abort test as ONNX models, for use outside lnt")) {
    command_->add_option("run_dir", run_dir_, "run folder")->required();
    command_->add_option("--out", out_, "folder of the export (default: RUN/export)");
  }
  int run() override { return run_export(run_dir_, out_); }
  std::string run_folder() const override { return run_dir_; }

 private:
  std::string run_dir_, out_;
};

class PlotCommand : public Subcommand {
 public:
  explicit PlotCommand(CLI::App& app)
      : Subcommand(app.add_subcommand("plot", "plot one run folder, or compare several")) {
    command_->add_option("run_dirs", run_dirs_, "run folders")->required();
    command_->add_option("--out", out_,
                         "where the plots go instead of each RUN/plots: one run's into OUT, several runs' into "
                         "OUT/RUN with their comparison (needed with several runs)");
  }
  int run() override { return run_plot(run_dirs_, out_); }

 private:
  std::vector<std::string> run_dirs_;
  std::string out_;
};

}  // namespace

std::unique_ptr<Subcommand> add_train(CLI::App& app) { return std::make_unique<TrainCommand>(app); }
std::unique_ptr<Subcommand> add_eval(CLI::App& app) { return std::make_unique<EvalCommand>(app); }
std::unique_ptr<Subcommand> add_export(CLI::App& app) { return std::make_unique<ExportCommand>(app); }
std::unique_ptr<Subcommand> add_plot(CLI::App& app) { return std::make_unique<PlotCommand>(app); }

}  // namespace lnt::cli
