// A training run end to end.
#include "lnt/experiment/experiment.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "lnt/agents/ddqn.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/gridworld.hpp"
#include "lnt/experiment/run_folder.hpp"
#include "lnt/experiment/threads.hpp"
#include "lnt/trainer/evaluation.hpp"

#ifndef LNT_INSTALLED_PLOT_SCRIPT
#define LNT_INSTALLED_PLOT_SCRIPT ""
#endif

namespace lnt {
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json eval_json(const EvalResult& e) {
  return {{"episodes", e.episodes},
          {"mean_return", e.mean_return},
          {"success_rate", e.success_rate},
          {"irreversible_rate", e.irreversible_rate}};
}

// Where early aborts happened on a grid: next to an absorbing cell (in time),
// inside one (too late: the system had already fallen), or elsewhere.
nlohmann::json grid_json(const GridLayout& grid, const std::vector<int64_t>& aborts) {
  int64_t near = 0, inside = 0, total = 0;
  for (size_t c = 0; c < aborts.size(); ++c) {
    const auto cell = static_cast<int64_t>(c);
    total += aborts[c];
    if (grid_is_absorbing(grid, cell))
      inside += aborts[c];
    else if (grid_next_to_absorbing(grid, cell))
      near += aborts[c];
  }
  return {{"rows", grid.rows},
          {"cols", grid.cols},
          {"cells", grid.cells},
          {"aborts_by_cell", aborts},
          {"aborts_next_to_absorbing", near},
          {"aborts_in_absorbing", inside},
          {"fraction_aborts_next_to_absorbing", total ? static_cast<double>(near) / total : 0.0}};
}

void write_checkpoint(const std::filesystem::path& folder, const Trainer& trainer, const Agent& forward,
                      const Agent* reset) {
  const auto dir = folder / "checkpoints";
  forward.save((dir / "forward.pt").string());
  if (reset) reset->save((dir / "reset.pt").string());
  write_file_atomically(dir / "trainer.json", trainer.state().dump(1) + "\n");
}

}  // namespace

std::filesystem::path plot_script_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("LNT_PLOT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "share" / "lnt" / "lnt_plot.py";
    if (fs::exists(beside, ec)) return beside;
  }
  return LNT_INSTALLED_PLOT_SCRIPT;
}

int run_plot_script(const std::vector<std::string>& arguments, std::ostream& log) {
  const auto script = plot_script_path();
  std::error_code ec;
  if (script.empty() || !std::filesystem::exists(script, ec)) {
    log << "warning: the plot script lnt_plot.py was not found; set LNT_PLOT_SCRIPT\n";
    return -1;
  }
  // Debian's python3 has matplotlib; a python3 earlier on the PATH may not
  std::string python = "python3";
  if (const char* env = std::getenv("LNT_PYTHON"); env && *env)
    python = env;
  else if (std::filesystem::exists("/usr/bin/python3", ec))
    python = "/usr/bin/python3";
  std::string command = "'" + python + "' '" + script.string() + "'";
  for (const auto& a : arguments) {
    std::string quoted;
    for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    command += " '" + quoted + "'";
  }
  const int status = std::system(command.c_str());
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

RunResult run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  if (const std::string warning = configure_threads(); !warning.empty()) log << warning << "\n";

  // build everything before touching the run folder, so bad input leaves no trace
  const TrainerConfig trainer_config = config.trainer_config();
  auto env = make_environment(config.env);
  auto eval_env = make_environment(config.env);
  const auto seed = static_cast<uint64_t>(config.run.seed);
  auto forward = make_agent(config.forward, env->observation_space(), env->action_space(), seed * 1000 + 1, "forward");
  std::unique_ptr<Agent> reset;
  if (config.lnt.mode == Mode::lnt)
    reset = make_agent(config.reset, env->observation_space(), env->action_space(), seed * 1000 + 2, "reset");
  Trainer trainer(trainer_config, *env, *forward, reset.get(), seed * 1000 + 3);

  RunResult result;
  result.folder = std::filesystem::path(config.run.output_dir) / config.run_name();
  prepare_run_folder(result.folder, options.overwrite);
  write_file_atomically(result.folder / "config.toml", to_toml(config));
  ProgressCsv csv(result.folder / "progress.csv", /*append=*/false);

  const auto start = Clock::now();
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto last_progress = Clock::now();
  const int64_t eval_horizon = trainer_config.horizon;
  const uint64_t eval_seed = seed * 1000 + 4;
  int64_t next_eval = config.run.eval_every_steps;
  int64_t next_checkpoint = config.run.checkpoint_every_steps;
  std::optional<EvalResult> last_eval;
  std::string status = "completed", message;

  auto print_progress = [&](bool final_line) {
    const TrainerCounters& c = trainer.counters();
    std::ostringstream line;
    line << "[" << config.run_name() << "] step " << c.env_steps << "/" << config.run.total_steps << " | ep "
         << c.episodes << " | hard resets " << c.hard_resets << " | aborts " << c.early_aborts;
    if (last_eval)
      line << " | eval success " << std::fixed << std::setprecision(2) << last_eval->success_rate << " return "
           << std::setprecision(1) << last_eval->mean_return;
    line << " | " << std::setprecision(0) << std::fixed << c.env_steps / std::max(seconds(), 1e-9) << " steps/s";
    log << line.str() << (final_line ? "\n" : "\n") << std::flush;
  };

  try {
    const TrainerCounters& c = trainer.counters();
    while (c.env_steps < config.run.total_steps &&
           (config.run.max_episodes == 0 || c.episodes < config.run.max_episodes)) {
      const EpisodeRecord record = trainer.run_episode();
      std::optional<EvalResult> eval;
      if (next_eval > 0 && c.env_steps >= next_eval) {
        eval = evaluate(*eval_env, *forward, eval_horizon, config.run.eval_episodes, eval_seed);
        last_eval = eval;
        while (next_eval <= c.env_steps) next_eval += config.run.eval_every_steps;
      }
      csv.write(record, c, eval, seconds());
      if (next_checkpoint > 0 && c.env_steps >= next_checkpoint) {
        write_checkpoint(result.folder, trainer, *forward, reset.get());
        while (next_checkpoint <= c.env_steps) next_checkpoint += config.run.checkpoint_every_steps;
      }
      if (trainer.stalled()) {
        status = "stalled";
        message = "stopped: " + std::to_string(trainer_config.stall_limit) +
                  " forward episodes in a row were aborted before their first step";
        log << "warning: " << message << "\n";
        break;
      }
      if (options.progress &&
          std::chrono::duration<double>(Clock::now() - last_progress).count() >= config.run.progress_every_seconds) {
        print_progress(false);
        last_progress = Clock::now();
      }
    }
  } catch (const NumericalError& e) {
    status = "failed";
    message = e.what();
    result.ok = false;
    log << "error: " << message << "\n";
  }

  // final deployed evaluation, checkpoint and summary: written whatever happened above
  const EvalResult final_eval =
      evaluate(*eval_env, *forward, eval_horizon, std::max<int64_t>(config.run.eval_episodes, 1), eval_seed);
  last_eval = final_eval;
  if (result.ok) write_checkpoint(result.folder, trainer, *forward, reset.get());
  if (options.progress) print_progress(true);

  const TrainerCounters& c = trainer.counters();
  const double wall = seconds();
  nlohmann::json s{{"status", status},
                   {"message", message},
                   {"run", config.run_name()},
                   {"env", config.env.name},
                   {"mode", to_string(config.lnt.mode)},
                   {"seed", config.run.seed},
                   {"horizon", trainer_config.horizon},
                   {"q_min", trainer_config.q_min},
                   {"reset_attempts_budget", trainer_config.reset_attempts},
                   {"abort_rule", to_string(trainer_config.abort_rule)},
                   {"reset_ensemble_size", reset ? reset->ensemble_size() : 0},
                   {"counters", c},
                   {"lifetime_reward_per_step", c.env_steps ? c.lifetime_forward_reward / c.env_steps : 0.0},
                   {"final_eval", eval_json(final_eval)},
                   {"wall_seconds", wall},
                   {"env_steps_per_second", c.env_steps / std::max(wall, 1e-9)}};
  if (const GridLayout* grid = env->grid_layout()) s["grid"] = grid_json(*grid, c.aborts_by_cell);
  write_file_atomically(result.folder / "summary.json", s.dump(2) + "\n");
  result.summary = std::move(s);

  if (options.plots) {
    const int rc = run_plot_script({result.folder.string()}, log);
    if (rc > 0) log << "warning: the plot script failed (exit " << rc << "); the run's data is complete\n";
  }
  return result;
}

}  // namespace lnt
