// A training run end to end.
#include "lnt/run/run.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/envs/check_environment.hpp"
#include "lnt/envs/python_envs.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/run/build_info.hpp"
#include "lnt/run/callbacks.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/phase_csv.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/run/session.hpp"
#include "lnt/trainer/evaluation.hpp"

#ifndef LNT_INSTALLED_PLOT_SCRIPT
#define LNT_INSTALLED_PLOT_SCRIPT ""
#endif

namespace lnt {

namespace {

std::filesystem::path& package_share_dir() {
  static std::filesystem::path dir;
  return dir;
}

}  // namespace

void set_package_share_dir(const std::filesystem::path& dir) { package_share_dir() = dir; }

std::filesystem::path plot_script_path() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("LNT_PLOT_SCRIPT"); env && *env) return env;
  std::error_code ec;
  if (const fs::path exe = own_executable(); !exe.empty()) {
    const fs::path beside = exe.parent_path().parent_path() / "share" / "lnt" / "lnt_plot.py";
    if (fs::exists(beside, ec)) return beside;
  }
  if (const fs::path package = package_share_dir() / "lnt_plot.py";
      !package_share_dir().empty() && fs::exists(package, ec))
    return package;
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
  // the script's lines, its errors too, go to `log`, as they come
  command += " 2>&1";
  std::cout.flush();
  std::cerr.flush();
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> chunk{};
  while (const size_t n = std::fread(chunk.data(), 1, chunk.size(), pipe))
    log.write(chunk.data(), static_cast<std::streamsize>(n));
  log.flush();
  const int status = ::pclose(pipe);
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

namespace {

// run.check_env: a short conformance check of the environment before training; UserError listing what fails.
void check_before_training(const EnvConfig& env) {
  CheckOptions options;
  options.steps = 1000;
  const std::vector<std::string> failures = check_environment(check_env_config(env), options);
  if (failures.empty()) return;
  std::string message =
      "environment '" + env.name + "' fails its conformance check (lnt check-env " + env.name + " says more):";
  for (const std::string& f : failures) message += "\n  - " + f;
  throw UserError(message + "\nrun.check_env=false trains without the check");
}

// The environment's state variables (the StateVariables facet), for phases.csv's end_<name> columns.
std::vector<std::string> state_variable_names(const Environment& env) {
  const auto* facet = dynamic_cast<const StateVariables*>(&env);
  if (!facet) return {};
  std::vector<std::string> names = facet->state_variable_names();
  if (names.size() > kMaxStateVariables) names.resize(kMaxStateVariables);
  return names;
}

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

// The clock of a run: wall seconds since it began, a resumed run's earlier ones included.
struct RunClock {
  double offset = 0.0;
  Clock::time_point start = Clock::now();
  double seconds() const { return offset + seconds_since(start); }
};

// The run's own periodic work, as callbacks (run/callbacks.hpp): its deployed evaluations, its records,
// its checkpoints and its progress lines. The loop calls them around the user's, in this order.

// A deployed evaluation every run.eval_every_steps: every callback hears of it before the episode's call.
class PeriodicEvaluation : public Callback {
 public:
  PeriodicEvaluation(Session& session, uint64_t seed, std::optional<EvalResult>& last, bool enabled)
      : session_(session), seed_(seed), last_(last) {
    if (enabled) next_ = next_multiple(session.trainer->counters().env_steps, session.config.run.eval_every_steps);
  }
  void attach(CallbackList& all) { all_ = &all; }
  std::string name() const override { return "evaluation"; }
  bool on_episode(RunContext& run, const EpisodeRecord&) override {
    if (next_ <= 0 || run.counters().env_steps < next_) return true;
    last_ = evaluate_policy();
    // the real-time loop: the system was held still while the evaluation ran on its own environment
    if (ControlClock* clock = session_.trainer->control_clock()) clock->hold();
    next_ = next_multiple(run.counters().env_steps, session_.config.run.eval_every_steps);
    run.publish_evaluation(*last_, *all_);
    return true;
  }
  EvalResult evaluate_policy() const {
    return evaluate(*session_.eval_env, session_.acting_forward(), session_.trainer_config.horizon,
                    std::max<int64_t>(session_.config.run.eval_episodes, 1), seed_);
  }

 private:
  Session& session_;
  uint64_t seed_;
  std::optional<EvalResult>& last_;
  CallbackList* all_ = nullptr;
  int64_t next_ = 0;
};

// progress.csv's row and phases.csv's rows of every episode.
class EpisodeRecords : public Callback {
 public:
  EpisodeRecords(ProgressCsv& progress, PhaseCsv& phases, const RunClock& clock)
      : progress_(progress), phases_(phases), clock_(clock) {}
  std::string name() const override { return "records"; }
  bool on_episode(RunContext& run, const EpisodeRecord& record) override {
    progress_.write(record, run.counters(), run.evaluation(), clock_.seconds());
    phases_.write(record);
    return true;
  }

 private:
  ProgressCsv& progress_;
  PhaseCsv& phases_;
  const RunClock& clock_;
};

// A checkpoint every run.checkpoint_every_steps (written by the loop, after every callback's calls).
class PeriodicCheckpoint : public Callback {
 public:
  PeriodicCheckpoint(int64_t env_steps, int64_t period) : period_(period), next_(next_multiple(env_steps, period)) {}
  std::string name() const override { return "checkpoints"; }
  bool on_episode(RunContext& run, const EpisodeRecord&) override {
    if (next_ > 0 && run.counters().env_steps >= next_) {
      run.request_checkpoint();
      next_ = next_multiple(run.counters().env_steps, period_);
    }
    return true;
  }

 private:
  int64_t period_, next_;
};

// A progress line every run.progress_every_seconds (with RunOptions::progress).
class ProgressLines : public Callback {
 public:
  ProgressLines(std::function<void()> print, double every_seconds) : print_(std::move(print)), every_(every_seconds) {}
  std::string name() const override { return "progress"; }
  bool on_episode(RunContext&, const EpisodeRecord&) override {
    if (seconds_since(last_) < every_) return true;
    print_();
    last_ = Clock::now();
    return true;
  }

 private:
  std::function<void()> print_;
  double every_;
  Clock::time_point last_ = Clock::now();
};

// The training loop of one run: episodes and their callbacks (the run's periodic work and the
// user's), checkpoints, and the reasons a run stops early.
class RunLoop {
 public:
  RunLoop(Session& session, const std::filesystem::path& folder, bool resumed, double wall_offset,
          const RunOptions& options)
      : session_(session),
        config_(session.config),
        folder_(folder),
        options_(options),
        log_(options.log ? *options.log : std::cerr),
        clock_{wall_offset},
        csv_(RunFolder(folder).progress(), /*append=*/resumed),
        phases_(RunFolder(folder).phases(), state_variable_names(*session.env), /*append=*/resumed),
        eval_seed_(evaluation_seed(config_.run.seed)),
        context_(session.config, session.trainer->counters(), &session.acting_forward(), folder, resumed),
        user_(std::make_shared<CallbackList>(options.callbacks)),
        evaluation_(std::make_shared<PeriodicEvaluation>(session, eval_seed_, last_eval_, options.evaluate)) {
    const TrainerCounters& c = session_.trainer->counters();
    context_.observe_from(&session_.trainer->observation());
    checkpoint_steps_ = resumed ? c.env_steps : -1;
    evaluation_->attach(all_);
    all_.add(evaluation_);
    all_.add(std::make_shared<EpisodeRecords>(csv_, phases_, clock_));
    all_.add(user_);
    all_.add(std::make_shared<PeriodicCheckpoint>(c.env_steps, config_.run.checkpoint_every_steps));
    if (options.progress)
      all_.add(std::make_shared<ProgressLines>([this] { print_progress(); }, config_.run.progress_every_seconds));
    if (resumed) restore_callbacks();
    if (!options.callbacks.empty())  // the trainer's step listener only for callbacks that may want steps
      session_.trainer->on_step([this](const StepEvent& step) { user_->on_step(context_, step); });
  }
  ~RunLoop() { session_.trainer->on_step(nullptr); }

  // Train to the budget, or until a signal, a stall, a callback's stop or an error;
  // then evaluate, checkpoint and summarise. `resumed` goes into the summary.
  RunSummary run(bool resumed) {
    try {
      all_.on_run_start(context_);
      while (within_budget()) {
        const EpisodeRecord record = session_.trainer->run_episode();
        log_episode_events(record);
        context_.begin_episode();
        all_.on_episode(context_, record);
        if (context_.checkpoint_requested()) save_checkpoint();
        if (stopped_early()) break;
      }
    } catch (const NumericalError& e) {
      status_ = RunStatus::failed;
      message_ = e.what();
      log_ << "error: " << message_ << "\n";
    } catch (const EnvironmentError& e) {
      stop_on_failure("environment '" + config_.env.name + "': ", e, "fix the environment");
    } catch (const CallbackError& e) {
      stop_on_failure("", e, "fix the callback");
    } catch (const IoError& e) {
      stop_on_write_failure(e);
    } catch (const RunAbandoned& e) {
      abandoned_ = true;
      status_ = RunStatus::stopped;
      message_ = std::string(e.what()) + " at step " + std::to_string(counters().env_steps) + "; " +
                 (checkpoint_steps_ < 0 ? "no checkpoint was written yet"
                                        : "the checkpoint of step " + std::to_string(checkpoint_steps_) + " is kept");
      log_ << message_ << "\n";
    }
    finish();
    if (options_.progress) print_progress();
    RunSummary s = summary(resumed);
    try {
      all_.on_run_end(context_, s);
    } catch (const CallbackError& e) {
      stop_on_failure("", e, "fix the callback");
      s.status = status_;
      s.message = message_;
    }
    return s;
  }

  // True when a file could not be written and the run stopped on it.
  bool write_failed() const { return write_failed_; }
  // What failed (the environment's or the callback's own exception where it threw one), or null.
  std::exception_ptr environment_failure() const { return broken_ && !callback_failed_ ? failure_ : nullptr; }
  std::exception_ptr callback_failure() const { return callback_failed_ ? failure_ : nullptr; }

 private:
  const TrainerCounters& counters() const { return session_.trainer->counters(); }
  std::string tag() const { return "[" + config_.run.name + "]"; }

  // A resumed run's callbacks get the states the checkpoint kept.
  void restore_callbacks() {
    const std::vector<std::string> fresh = user_->restore(session_.callback_state);
    if (session_.callback_state.is_array() && !session_.callback_state.empty() && !fresh.empty()) {
      std::string names;
      for (const std::string& n : fresh) names += (names.empty() ? "" : ", ") + n;
      log_ << "warning: the checkpoint holds no state for the callbacks " << names
           << " (the run was saved with other callbacks, or in another order): they start afresh\n";
    }
  }

  // The checkpoint of the episode just reported, with the callbacks' states, then their on_checkpoint.
  void save_checkpoint() {
    session_.callback_state = options_.callbacks.empty() ? nlohmann::json() : user_->state();
    session_.save_checkpoint(folder_, clock_.seconds());
    if (ControlClock* clock = session_.trainer->control_clock()) clock->hold();  // held still while it wrote
    checkpoint_steps_ = counters().env_steps;
    all_.on_checkpoint(context_);
  }

  // After the loop: the final deployed evaluation and the last checkpoint, whatever happened in it
  // (once the environment or a callback failed, no more steps are taken and no checkpoint of a state
  // nobody can trust is written: the summary keeps the last evaluation).
  // A run abandoned inside an episode evaluates the idle policy only and writes no checkpoint.
  void finish() {
    if (!broken_) {
      try {
        if (options_.evaluate && !abandoned_) last_eval_ = evaluation_->evaluate_policy();
        idle_eval_ = idle_evaluation(*session_.eval_env, session_.trainer_config.horizon,
                                     std::max<int64_t>(config_.run.eval_episodes, 1), eval_seed_);
      } catch (const EnvironmentError& e) {
        stop_on_failure("environment '" + config_.env.name + "': ", e, "fix the environment");
      }
    }
    if (!last_eval_) last_eval_ = EvalResult{};
    if (status_ != RunStatus::failed && !write_failed_ && !broken_ && !abandoned_) {
      try {
        save_checkpoint();
      } catch (const IoError& e) {
        stop_on_write_failure(e);
      } catch (const CallbackError& e) {
        stop_on_failure("", e, "fix the callback");
      }
    }
  }

  // A file could not be written (a full disk): the run stops at once, no
  // checkpoint is attempted, and the last complete one is where it resumes.
  void stop_on_write_failure(const IoError& e) {
    write_failed_ = true;
    status_ = RunStatus::interrupted;
    message_ =
        std::string(e.what()) +
        (checkpoint_steps_ < 0 ? std::string("; no checkpoint was written yet: make room, then start the run again")
                               : "; the checkpoint of step " + std::to_string(checkpoint_steps_) +
                                     " and the rows before it are kept: make room, then " + options_.resume_command +
                                     " " + folder_.string() + " continues the run");
    log_ << "error: " << message_ << "\n";
  }

  // The environment or a callback threw (or the environment returned a value that is not finite): the run
  // stops, failed, with no checkpoint of a state nobody can trust; the last periodic one is where it resumes.
  // Called in the catch block of `e`.
  void stop_on_failure(const std::string& who, const std::exception& e, const std::string& fix) {
    broken_ = true;
    callback_failed_ = dynamic_cast<const CallbackError*>(&e) != nullptr;
    failure_ = std::current_exception();  // called in its catch block: the exception as thrown, not sliced
    try {
      std::rethrow_if_nested(e);
    } catch (...) {
      failure_ = std::current_exception();  // its own exception, as it was
    }
    status_ = RunStatus::failed;
    message_ = who + e.what() + "; " +
               (checkpoint_steps_ < 0
                    ? "no checkpoint was written yet: " + fix + ", then start the run again"
                    : "the checkpoint of step " + std::to_string(checkpoint_steps_) + " is kept: " + fix + ", then " +
                          options_.resume_command + " " + folder_.string() + " continues from it");
    log_ << "error: " << message_ << "\n";
  }

  bool within_budget() const {
    return counters().env_steps < config_.run.total_steps &&
           (config_.run.max_episodes == 0 || counters().episodes < config_.run.max_episodes);
  }

  // The counted, logged events of an episode: stall hard resets and simulation failures.
  void log_episode_events(const EpisodeRecord& record) {
    const TrainerCounters& c = counters();
    if (record.stall_hard_reset)
      log_ << tag() << " episode " << record.episode << ", step " << c.env_steps << ": "
           << session_.trainer_config.stall_limit
           << " forward episodes in a row vetoed before their first step; hard reset (" << c.stall_hard_resets
           << " so far)" << std::endl;
    if (record.simulation_failure)
      log_ << tag() << " episode " << record.episode << ", step " << c.env_steps << ": " << record.simulation_failure
           << "; hard reset (" << c.simulation_failures << " so far)" << std::endl;
  }

  // A stop signal (checkpointed, resumable), a callback's stop or a stalled trainer ends the run here.
  bool stopped_early() {
    if (context_.stop_requested() && within_budget()) {  // at its budget, a run is complete whatever was asked
      status_ = RunStatus::stopped;
      message_ = "stopped by " + context_.stopped_by() + " at step " + std::to_string(counters().env_steps) + " of " +
                 std::to_string(config_.run.total_steps) + "; " + options_.resume_command + " " + folder_.string() +
                 " goes on";
      log_ << message_ << "\n";
      return true;
    }
    if (const int signal = stop_signal()) {
      status_ = RunStatus::interrupted;
      message_ = "stopped by signal " + std::to_string(signal) + " (" + strsignal(signal) + ") at step " +
                 std::to_string(counters().env_steps) + "; " + options_.resume_command + " " + folder_.string() +
                 " continues it";
    } else if (options_.should_stop && options_.should_stop()) {
      status_ = RunStatus::interrupted;
      message_ = "stopped by the caller at step " + std::to_string(counters().env_steps) + "; resuming " +
                 folder_.string() + " continues it";
    } else if (session_.trainer->stalled()) {
      status_ = RunStatus::stalled;
      message_ = "stopped: " + std::to_string(session_.trainer_config.stall_limit) +
                 " forward episodes in a row were aborted before their first step";
    } else {
      return false;
    }
    log_ << "warning: " << message_ << "\n";
    return true;
  }

  void print_progress() {
    const TrainerCounters& c = counters();
    std::ostringstream line;
    line << tag() << " step " << c.env_steps << "/" << config_.run.total_steps << " | ep " << c.episodes
         << " | hard resets " << c.hard_resets << " | aborts " << c.early_aborts;
    if (last_eval_)
      line << " | eval success " << std::fixed << std::setprecision(2) << last_eval_->success_rate << " return "
           << std::setprecision(1) << last_eval_->mean_return;
    line << " | " << std::setprecision(0) << std::fixed << c.env_steps / std::max(clock_.seconds(), 1e-9) << " steps/s";
    log_ << line.str() << std::endl;
  }

  RunSummary summary(bool resumed) const {
    const TrainerCounters& c = counters();
    const TrainerConfig& t = session_.trainer_config;
    RunSummary s;
    s.status = status_;
    s.message = message_;
    s.run = config_.run.name;
    s.env = config_.env.name;
    s.mode = t.mode;
    s.seed = config_.run.seed;
    s.total_steps = config_.run.total_steps;
    s.horizon = t.horizon;
    s.q_min = t.q_min;
    s.reset_attempts_budget = t.reset_attempts;
    s.abort_rule = t.abort_rule;
    const CriticValues* reset_critics = session_.reset ? facet<CriticValues>(*session_.reset) : nullptr;
    s.reset_ensemble_size = reset_critics ? reset_critics->ensemble_size() : 0;
    s.counters = c;
    s.lifetime_reward_per_step = c.env_steps ? c.lifetime_forward_reward / c.env_steps : 0.0;
    s.final_eval = *last_eval_;
    s.idle_eval = idle_eval_;
    s.eval_trend =
        eval_trend(run_evaluations(RunFolder(folder_).progress(), s.final_eval, c.env_steps), config_.run.eval_last_k);
    s.resumed = resumed;
    s.wall_seconds = clock_.seconds();
    s.env_steps_per_second = c.env_steps / std::max(s.wall_seconds, 1e-9);
    s.grid = session_.abort_map->summary();
    s.protocol = t.protocol;
    try {
      s.phases = summarise_phases(RunFolder(folder_).phases(), config_.run.total_steps);
    } catch (const UserError& e) {
      log_ << "warning: " << e.what() << "; the summary has no phase figures\n";
    }
    s.build = build_info();
    if (const ControlClock* clock = session_.trainer->control_clock()) {
      nlohmann::json real_time = clock->summary();
      if (session_.real_time) real_time["learner"] = session_.real_time->summary(c.env_steps);
      s.real_time = real_time;
    }
    return s;
  }

  Session& session_;
  const ExperimentConfig& config_;
  std::filesystem::path folder_;
  const RunOptions& options_;
  std::ostream& log_;
  RunClock clock_;
  ProgressCsv csv_;
  PhaseCsv phases_;
  uint64_t eval_seed_;
  std::optional<EvalResult> last_eval_;
  std::optional<EvalResult> idle_eval_;  // The zero action on the final evaluation's episodes.
  RunContext context_;
  std::shared_ptr<CallbackList> user_;  // RunOptions::callbacks.
  std::shared_ptr<PeriodicEvaluation> evaluation_;
  CallbackList all_;               // The run's own callbacks around the user's.
  int64_t checkpoint_steps_ = -1;  // Env steps of the last checkpoint written or resumed from; -1: none.
  bool write_failed_ = false;
  bool broken_ = false;           // The environment or a callback failed: no more steps, no checkpoint.
  bool abandoned_ = false;        // The caller ended the run inside an episode (RunAbandoned).
  bool callback_failed_ = false;  // ... and it was a callback.
  std::exception_ptr failure_;    // Its own exception.
  RunStatus status_ = RunStatus::completed;
  std::string message_;
};

// Train, then write summary.json and the plots.
RunResult train(Session& session, const std::filesystem::path& folder, bool resumed, double wall_offset,
                const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  RunResult result;
  result.folder = folder;
  RunLoop loop(session, folder, resumed, wall_offset, options);
  result.summary = loop.run(resumed);
  result.ok = result.summary.status != RunStatus::failed && !loop.write_failed();
  result.environment_failure = loop.environment_failure();
  result.callback_failure = loop.callback_failure();
  try {
    if (const ControlClock* clock = session.trainer->control_clock())
      write_file_atomically(RunFolder(folder).control(), clock->histogram_csv());
    write_file_atomically(RunFolder(folder).summary(), nlohmann::json(result.summary).dump(2) + "\n");
  } catch (const IoError& e) {
    log << "error: " << e.what() << "\n";
    result.ok = false;
    return result;
  }
  const bool stopped = result.summary.status == RunStatus::interrupted;
  if (options.plots && !loop.write_failed() && (options.plots_when_stopped || !stopped)) {
    const int rc = run_plot_script({folder.string()}, log);
    if (rc > 0) log << "warning: the plot script failed (exit " << rc << "); the run's data is complete\n";
  }
  return result;
}

}  // namespace

RunResult train_run(const ExperimentConfig& config, const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  if (const std::string warning = configure_runtime(); !warning.empty()) log << warning << "\n";
  Session session(config, options.forward_agent);
  if (session.config.run.check_env) check_before_training(session.config.env);
  const std::filesystem::path folder = std::filesystem::path(session.config.run.output_dir) / session.config.run.name;
  const FolderLock lock(folder, "lnt train");  // before anything in the folder is looked at
  prepare_run_folder(folder, options.overwrite);
  write_file_atomically(RunFolder(folder).config(), to_toml(session.config));
  record_plugins(folder);  // so that --resume, eval, export and render load them again
  return train(session, folder, /*resumed=*/false, 0.0, options);
}

namespace {

// Whether the folder's summary.json says its run completed.
bool completed_before(const std::filesystem::path& folder) {
  if (!std::filesystem::exists(RunFolder(folder).summary())) return false;
  try {
    return read_run_summary(folder).status == RunStatus::completed;
  } catch (const std::exception&) {
    return false;  // a summary this lnt cannot read does not make the run complete
  }
}

}  // namespace

RunResult resume_run(const std::filesystem::path& folder, const std::vector<std::string>& overrides,
                     const RunOptions& options, CheckpointGeneration from) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  const auto config_path = RunFolder(folder).config();
  if (!std::filesystem::exists(config_path))
    throw UserError("'" + folder.string() + "' is not a run folder (no config.toml)");
  const FolderLock lock(folder, "lnt train --resume");
  const ReadingRunFolder record;  // its env.python is imported only when named or trusted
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
    throw ConfigError(
        "a resumed run may change only run.total_steps, run.max_episodes, run.eval_every_steps, "
        "run.checkpoint_every_steps and run.progress_every_seconds");

  if (const std::string warning = configure_runtime(); !warning.empty()) log << warning << "\n";
  Session session(config, options.forward_agent);
  const double wall = session.load_checkpoint(folder, from);
  const TrainerCounters& done = session.trainer->counters();
  // a run whose summary says completed has nothing left to do without a new budget (its last episode may
  // have ended past it); a checkpoint at its budget without that summary still ends the run properly
  if (config.run.total_steps == saved.run.total_steps && done.env_steps >= config.run.total_steps &&
      completed_before(folder))
    throw ConfigError("'" + folder.string() + "' is complete: " + std::to_string(done.env_steps) +
                      " env steps of run.total_steps = " + std::to_string(config.run.total_steps) +
                      "; give a larger run.total_steps=N to go on");
  if (config.run.total_steps < done.env_steps)
    throw ConfigError("run.total_steps=" + std::to_string(config.run.total_steps) + " is fewer steps than the " +
                      std::to_string(done.env_steps) + " the checkpoint of '" + folder.string() +
                      "' has taken already: a resumed run can only go on");
  if (config.run.max_episodes > 0 && config.run.max_episodes < done.episodes)
    throw ConfigError("run.max_episodes=" + std::to_string(config.run.max_episodes) + " is fewer episodes than the " +
                      std::to_string(done.episodes) + " the checkpoint of '" + folder.string() +
                      "' has run already: a resumed run can only go on");
  if (from == CheckpointGeneration::previous) {
    promote_previous_checkpoint(folder);
    log << "resuming from the previous checkpoint (step " << session.trainer->counters().env_steps
        << "); the damaged latest one is kept in " << RunFolder(folder).damaged_checkpoints().string() << "\n";
  }
  truncate_progress(RunFolder(folder).progress(), session.trainer->counters().episodes);
  truncate_phases(RunFolder(folder).phases(), session.trainer->counters().episodes);
  write_file_atomically(config_path, to_toml(config));
  return train(session, folder, /*resumed=*/true, wall, options);
}

}  // namespace lnt
