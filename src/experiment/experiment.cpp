// A training run end to end.
#include "lnt/experiment/experiment.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "lnt/agents/ddqn.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/gridworld.hpp"
#include "lnt/experiment/run_folder.hpp"
#include "lnt/experiment/runtime.hpp"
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

namespace {

// Everything one run holds: environments, agents and the trainer, built from
// the config before the run folder is touched, so bad input leaves no trace.
struct Session {
  ExperimentConfig config;
  TrainerConfig trainer_config;
  std::unique_ptr<Environment> env, eval_env;
  std::unique_ptr<Agent> forward, reset;
  std::unique_ptr<Trainer> trainer;

  explicit Session(const ExperimentConfig& c) : config(c), trainer_config(c.trainer_config()) {
    env = make_environment(c.env);
    eval_env = make_environment(c.env);
    const auto seed = static_cast<uint64_t>(c.run.seed);
    forward = make_agent(c.forward, env->observation_space(), env->action_space(), seed * 1000 + 1, "forward");
    if (c.lnt.mode == Mode::lnt)
      reset = make_agent(c.reset, env->observation_space(), env->action_space(), seed * 1000 + 2, "reset");
    trainer = std::make_unique<Trainer>(trainer_config, *env, *forward, reset.get(), seed * 1000 + 3);
  }

  // Write checkpoints/ whole: into a fresh folder, then swapped in, so that a
  // run killed while saving keeps its previous checkpoint (in checkpoints.old).
  void save_checkpoint(const std::filesystem::path& folder, double wall_seconds) const {
    namespace fs = std::filesystem;
    const fs::path dir = folder / "checkpoints", fresh = folder / "checkpoints.tmp", old = folder / "checkpoints.old";
    fs::remove_all(fresh);
    fs::create_directories(fresh);
    forward->save((fresh / "forward.pt").string());
    if (reset) reset->save((fresh / "reset.pt").string());
    const std::vector<double> env_state = env->save_state();
    nlohmann::json state{{"trainer", trainer->state()},
                         {"env_state", env_state.empty() ? nlohmann::json() : nlohmann::json(env_state)},
                         {"wall_seconds", wall_seconds}};
    write_file_atomically(fresh / "trainer.json", state.dump(1) + "\n");
    fs::remove_all(old);
    if (fs::exists(dir)) fs::rename(dir, old);
    fs::rename(fresh, dir);
    fs::remove_all(old);
  }

  // Restore a checkpoint; returns the wall seconds the run had used.
  double load_checkpoint(const std::filesystem::path& folder) {
    const auto dir = folder / "checkpoints";
    std::ifstream in(dir / "trainer.json");
    if (!in) throw UserError("run folder '" + folder.string() + "' has no checkpoint (checkpoints/trainer.json)");
    const nlohmann::json state = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (state.is_discarded() || !state.contains("trainer"))
      throw UserError("'" + (dir / "trainer.json").string() + "' is not a checkpoint lnt wrote");
    if (state["env_state"].is_null())
      throw UserError("environment '" + config.env.name +
                      "' does not save its state (Environment::save_state), so this run cannot be resumed");
    forward->load((dir / "forward.pt").string());
    if (reset) reset->load((dir / "reset.pt").string());
    trainer->load_state(state["trainer"]);
    env->load_state(state["env_state"].get<std::vector<double>>());
    return state.value("wall_seconds", 0.0);
  }
};

// The smallest multiple of `period` above `steps` (0 when periodic work is off).
int64_t next_multiple(int64_t steps, int64_t period) { return period > 0 ? (steps / period + 1) * period : 0; }

// Keep the header and the rows of the episodes a checkpoint covers.
void truncate_progress(const std::filesystem::path& path, int64_t episodes) {
  std::ifstream in(path);
  std::string line, kept;
  int64_t row = -1;
  while (std::getline(in, line) && row < episodes) {
    kept += line + "\n";
    ++row;
  }
  in.close();
  write_file_atomically(path, kept);
}

RunResult train(Session& session, const std::filesystem::path& folder, bool resumed, double wall_offset,
                const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  const ExperimentConfig& config = session.config;
  const TrainerConfig& trainer_config = session.trainer_config;
  Trainer& trainer = *session.trainer;
  Agent& forward = *session.forward;
  RunResult result;
  result.folder = folder;
  ProgressCsv csv(folder / "progress.csv", /*append=*/resumed);

  const auto start = Clock::now();
  auto seconds = [&] { return wall_offset + std::chrono::duration<double>(Clock::now() - start).count(); };
  auto last_progress = Clock::now();
  const int64_t eval_horizon = trainer_config.horizon;
  const uint64_t eval_seed = static_cast<uint64_t>(config.run.seed) * 1000 + 4;
  const TrainerCounters& c = trainer.counters();
  int64_t next_eval = next_multiple(c.env_steps, config.run.eval_every_steps);
  int64_t next_checkpoint = next_multiple(c.env_steps, config.run.checkpoint_every_steps);
  std::optional<EvalResult> last_eval;
  std::string status = "completed", message;

  auto print_progress = [&] {
    std::ostringstream line;
    line << "[" << config.run_name() << "] step " << c.env_steps << "/" << config.run.total_steps << " | ep "
         << c.episodes << " | hard resets " << c.hard_resets << " | aborts " << c.early_aborts;
    if (last_eval)
      line << " | eval success " << std::fixed << std::setprecision(2) << last_eval->success_rate << " return "
           << std::setprecision(1) << last_eval->mean_return;
    line << " | " << std::setprecision(0) << std::fixed
         << c.env_steps / std::max(seconds(), 1e-9) << " steps/s";
    log << line.str() << std::endl;
  };

  try {
    while (c.env_steps < config.run.total_steps &&
           (config.run.max_episodes == 0 || c.episodes < config.run.max_episodes)) {
      const EpisodeRecord record = trainer.run_episode();
      if (record.stall_hard_reset)
        log << "[" << config.run_name() << "] episode " << record.episode << ", step " << c.env_steps << ": "
            << trainer_config.stall_limit << " forward episodes in a row vetoed before their first step; hard reset ("
            << c.stall_hard_resets << " so far)" << std::endl;
      if (record.simulation_failure)
        log << "[" << config.run_name() << "] episode " << record.episode << ", step " << c.env_steps << ": "
            << record.simulation_failure << "; hard reset (" << c.simulation_failures << " so far)" << std::endl;
      std::optional<EvalResult> eval;
      if (next_eval > 0 && c.env_steps >= next_eval) {
        eval = evaluate(*session.eval_env, forward, eval_horizon, config.run.eval_episodes, eval_seed);
        last_eval = eval;
        next_eval = next_multiple(c.env_steps, config.run.eval_every_steps);
      }
      csv.write(record, c, eval, seconds());
      if (next_checkpoint > 0 && c.env_steps >= next_checkpoint) {
        session.save_checkpoint(folder, seconds());
        next_checkpoint = next_multiple(c.env_steps, config.run.checkpoint_every_steps);
      }
      if (const int signal = stop_signal()) {
        status = "interrupted";
        message = "stopped by signal " + std::to_string(signal) + " (" + strsignal(signal) + ") at step " +
                  std::to_string(c.env_steps) + "; lnt train --resume " + folder.string() + " continues it";
        log << "warning: " << message << "\n";
        break;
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
        print_progress();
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
      evaluate(*session.eval_env, forward, eval_horizon, std::max<int64_t>(config.run.eval_episodes, 1), eval_seed);
  last_eval = final_eval;
  if (result.ok) session.save_checkpoint(folder, seconds());
  if (options.progress) print_progress();

  const double wall = seconds();
  nlohmann::json s{{"status", status},
                   {"message", message},
                   {"run", config.run_name()},
                   {"env", config.env.name},
                   {"mode", to_string(config.lnt.mode)},
                   {"seed", config.run.seed},
                   {"total_steps", config.run.total_steps},
                   {"horizon", trainer_config.horizon},
                   {"q_min", trainer_config.q_min},
                   {"reset_attempts_budget", trainer_config.reset_attempts},
                   {"abort_rule", to_string(trainer_config.abort_rule)},
                   {"reset_ensemble_size", session.reset ? session.reset->ensemble_size() : 0},
                   {"counters", c},
                   {"lifetime_reward_per_step", c.env_steps ? c.lifetime_forward_reward / c.env_steps : 0.0},
                   {"final_eval", eval_json(final_eval)},
                   {"resumed", resumed},
                   {"wall_seconds", wall},
                   {"env_steps_per_second", c.env_steps / std::max(wall, 1e-9)}};
  if (const GridLayout* grid = session.env->grid_layout()) s["grid"] = grid_json(*grid, c.aborts_by_cell);
  write_file_atomically(folder / "summary.json", s.dump(2) + "\n");
  result.summary = std::move(s);

  if (options.plots) {
    const int rc = run_plot_script({folder.string()}, log);
    if (rc > 0) log << "warning: the plot script failed (exit " << rc << "); the run's data is complete\n";
  }
  return result;
}

}  // namespace

RunResult run_experiment(const ExperimentConfig& config, const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  if (const std::string warning = configure_runtime(); !warning.empty()) log << warning << "\n";
  Session session(config);
  const std::filesystem::path folder = std::filesystem::path(config.run.output_dir) / config.run_name();
  prepare_run_folder(folder, options.overwrite);
  write_file_atomically(folder / "config.toml", to_toml(config));
  return train(session, folder, /*resumed=*/false, 0.0, options);
}

RunResult resume_experiment(const std::filesystem::path& folder, const std::vector<std::string>& overrides,
                            const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  const auto config_path = folder / "config.toml";
  if (!std::filesystem::exists(config_path))
    throw UserError("'" + folder.string() + "' is not a run folder (no config.toml)");
  const ExperimentConfig saved = load_config(config_path.string());
  const ExperimentConfig config = load_config(config_path.string(), overrides);
  // only the budget and the bookkeeping may change: anything else would not be the same run
  ExperimentConfig same = config;
  same.run.total_steps = saved.run.total_steps;
  same.run.max_episodes = saved.run.max_episodes;
  same.run.eval_every_steps = saved.run.eval_every_steps;
  same.run.checkpoint_every_steps = saved.run.checkpoint_every_steps;
  same.run.progress_every_seconds = saved.run.progress_every_seconds;
  if (to_toml(same) != to_toml(saved))
    throw ConfigError("a resumed run may change only run.total_steps, run.max_episodes, run.eval_every_steps, "
                      "run.checkpoint_every_steps and run.progress_every_seconds");

  if (const std::string warning = configure_runtime(); !warning.empty()) log << warning << "\n";
  Session session(config);
  const double wall = session.load_checkpoint(folder);
  truncate_progress(folder / "progress.csv", session.trainer->counters().episodes);
  write_file_atomically(config_path, to_toml(config));
  return train(session, folder, /*resumed=*/true, wall, options);
}

}  // namespace lnt
