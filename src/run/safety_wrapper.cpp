// The safety wrapper (safety_wrapper.hpp): an lnt run on a thread of its own whose forward agent is the
// caller. The two threads take turns: the run goes on only while the caller waits in step(), reset() or
// close(), and pauses where it needs the caller: when its forward agent must learn from a step it took
// (the caller's step() returns then), after every episode (where reset() and close() find it), and at its
// first proposal. The caller's action waits in a queue for the run's next proposal. What the caller sees of
// a step is read from the run's counters and the forward transitions it handed its forward agent.
#include "lnt/run/safety_wrapper.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <thread>

#include "lnt/core/error.hpp"
#include "lnt/run/callbacks.hpp"
#include "lnt/run/run_summary.hpp"

namespace lnt {

struct SafetyWrapper::Impl {
  // Where the run is paused for the caller.
  enum class Pause {
    none,         // The run's thread is running.
    proposal,     // Its forward agent must propose the first action (a fresh or resumed run's start).
    learn,        // Its forward agent must learn from the step it took.
    episode_end,  // An episode ended: its progress.csv row is written; the next starts from observation().
    ended,        // The run ended (summary.json written, or it failed before it began).
  };
  // What the caller is handed of a forward transition the run gave its forward agent.
  struct ForwardTransition {
    std::vector<float> next_observation;
    double reward = 0.0;
    bool terminal = false;
  };

  ExperimentConfig config;
  SafetyWrapperOptions options;

  std::mutex mutex;
  std::condition_variable turn_changed;
  bool run_has_turn = true;
  Pause pause = Pause::none;
  std::thread thread;

  // Set by the run's thread before its first pause.
  Space observation_space, action_space;
  RunContext* run = nullptr;  // While the run goes on.
  RunConfig budget;           // The resolved [run].
  int64_t horizon = 0;
  int64_t stall_limit = 0;
  TrainerCounters final_counters;  // Once it ended.
  std::filesystem::path folder;
  // From the run to the caller.
  std::vector<float> taken_at;  // The observation where the caller's latest action was proposed.
  // The forward transitions since the caller's latest action was taken: the first seen_count of `seen`,
  // whose buffers are kept from step to step.
  std::vector<ForwardTransition> seen;
  size_t seen_count = 0;
  TrainerCounters at_action;        // The counters when it was taken.
  int64_t phase_episode = 0;        // The episode whose forward phase phase_steps counts.
  int64_t phase_steps = 0;          // Its forward steps so far.
  StepResult forward_result;        // The environment's answer to the latest forward step.
  std::optional<RunResult> result;  // Once the run ended.
  std::exception_ptr error;         // What train_run/resume_run threw, if it threw.
  // From the caller to the run.
  Action action;
  bool action_queued = false;  // The caller's action, for the run's next proposal.
  bool closing = false;

  // The caller's side.
  bool started = false;          // reset() was called once.
  int64_t steps_in_episode = 0;  // step() calls since the latest reset().
  SafetyStep last;
  bool failure_raised = false;

  // On the run's thread: give the caller the turn and wait for it back.
  void pause_for_caller(Pause where) {
    std::unique_lock lock(mutex);
    pause = where;
    run_has_turn = false;
    turn_changed.notify_all();
    turn_changed.wait(lock, [&] { return run_has_turn; });
    pause = Pause::none;
  }
  // On the caller's thread: give the run the turn and wait until it pauses again.
  void run_until_pause() {
    std::unique_lock lock(mutex);
    run_has_turn = true;
    turn_changed.notify_all();
    turn_changed.wait(lock, [&] { return !run_has_turn; });
  }

  void run_on_this_thread();
  void check_config() const;
  // The run goes on after this episode: within run.total_steps and run.max_episodes, and not stalled.
  bool within_budget() const;
  bool episode_over() const { return last.terminated || last.truncated || last.teleported; }
  [[noreturn]] void throw_ended();
  void read_step(std::span<float> observation, StepResult& out);
};

namespace {

using Pause = SafetyWrapper::Impl::Pause;

// The run's forward agent: the caller, across the pauses.
class CallerAgent : public Agent {
 public:
  explicit CallerAgent(SafetyWrapper::Impl& wrapper) : wrapper_(wrapper) {}
  void act(std::span<const float> observation, bool explore, Action& action) override;
  void observe(const Transition& t) override {
    if (wrapper_.seen_count == wrapper_.seen.size()) wrapper_.seen.emplace_back();
    SafetyWrapper::Impl::ForwardTransition& seen = wrapper_.seen[wrapper_.seen_count++];
    seen.next_observation.assign(t.next_observation.begin(), t.next_observation.end());
    seen.reward = t.reward;
    seen.terminal = t.terminal;
    ++wrapper_.phase_steps;
  }
  // The caller learns from the step now, in its own time: the run waits.
  UpdateStats update() override {
    wrapper_.pause_for_caller(Pause::learn);
    return {};
  }
  void save(const std::string& path) const override {
    std::ofstream out(path);
    out << "the forward learner of this run is a safety wrapper's caller: lnt keeps none of its state\n";
    if (!out) throw IoError("cannot write '" + path + "'");
  }
  void load(const std::string&) override {}

 private:
  SafetyWrapper::Impl& wrapper_;
};

void CallerAgent::act(std::span<const float> observation, bool explore, Action& action) {
  SafetyWrapper::Impl& w = wrapper_;
  if (!explore) {  // a deployed evaluation, between episodes
    if (!w.options.policy)
      throw UserError("the safety wrapper's run evaluates its forward policy, and the wrapper was given none");
    w.options.policy(observation, action);
    return;
  }
  if (w.run->counters().episodes != w.phase_episode) {
    w.phase_episode = w.run->counters().episodes;
    w.phase_steps = 0;
  }
  if (!w.action_queued && !w.closing) w.pause_for_caller(Pause::proposal);
  if (w.closing)
    throw RunAbandoned("the safety wrapper was closed in the middle of episode " +
                       std::to_string(w.run->counters().episodes));
  w.action_queued = false;
  w.taken_at.assign(observation.begin(), observation.end());
  w.seen_count = 0;
  w.at_action = w.run->counters();
  action = w.action;
}

// Keeps the environment's answer to each forward step, and pauses the run after every episode.
class EpisodePause : public Callback {
 public:
  explicit EpisodePause(SafetyWrapper::Impl& wrapper) : wrapper_(wrapper) {}
  std::string name() const override { return "safety_wrapper"; }
  void on_run_start(RunContext& run) override {
    wrapper_.run = &run;
    wrapper_.folder = run.folder();
    wrapper_.budget = run.config().run;
    wrapper_.horizon = run.config().env.horizon;
    wrapper_.stall_limit = run.config().lnt.stall_limit;
  }
  bool on_step(RunContext&, const StepEvent& step) override {
    if (std::strcmp(step.phase, "forward") == 0) wrapper_.forward_result = *step.result;
    return true;
  }
  bool on_episode(RunContext&, const EpisodeRecord&) override {
    if (!wrapper_.closing) wrapper_.pause_for_caller(Pause::episode_end);
    return !wrapper_.closing;  // false: the run stops after this episode, checkpointed
  }

 private:
  SafetyWrapper::Impl& wrapper_;
};

}  // namespace

void SafetyWrapper::Impl::check_config() const {
  const auto refuse = [](const std::string& what) {
    throw ConfigError(what +
                      " needs lnt's forward agent inside the reset phase; a safety wrapper's forward learner is its "
                      "caller's: turn it off to wrap a learner");
  };
  if (config.lnt.hand_back) refuse("lnt.hand_back = true");
  if (config.failure.enabled) refuse("failure.enabled = true (the failure critic reads the forward policy)");
}

void SafetyWrapper::Impl::run_on_this_thread() {
  RunOptions run_options;
  run_options.overwrite = options.overwrite;
  run_options.progress = false;
  run_options.plots = options.plots;
  run_options.log = options.log;
  run_options.callbacks = options.callbacks;
  run_options.callbacks.push_back(std::make_shared<EpisodePause>(*this));
  run_options.forward_agent = [this](const Environment& env) -> std::unique_ptr<Agent> {
    observation_space = env.observation_space();
    action_space = env.action_space();
    action = Action::for_space(action_space);
    return std::make_unique<CallerAgent>(*this);
  };
  run_options.evaluate = static_cast<bool>(options.policy);
  run_options.resume_command = "a safety wrapper resuming";
  try {
    if (options.resume.empty())
      result = train_run(config, run_options);
    else
      result = resume_run(options.resume, {"run.total_steps=" + std::to_string(config.run.total_steps)}, run_options);
  } catch (...) {
    error = std::current_exception();
  }
  if (result) final_counters = result->summary.counters;
  run = nullptr;  // its context is gone
  std::unique_lock lock(mutex);
  pause = Pause::ended;
  run_has_turn = false;
  turn_changed.notify_all();
}

bool SafetyWrapper::Impl::within_budget() const {
  const TrainerCounters& c = run->counters();
  return c.env_steps < budget.total_steps && (budget.max_episodes == 0 || c.episodes < budget.max_episodes) &&
         c.stalled_episodes_in_a_row < stall_limit;
}

SafetyWrapper::SafetyWrapper(const ExperimentConfig& config, SafetyWrapperOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->options = std::move(options);
  impl_->check_config();
  impl_->thread = std::thread([impl = impl_.get()] { impl->run_on_this_thread(); });
  impl_->run_until_pause();  // to the first proposal, at the start
  if (impl_->error) {
    impl_->thread.join();
    std::rethrow_exception(impl_->error);
  }
}

SafetyWrapper::~SafetyWrapper() {
  try {
    close();
  } catch (...) {  // a destructor does not throw: close() says it, and the run folder keeps it
  }
  if (impl_->thread.joinable()) impl_->thread.join();
}

const Space& SafetyWrapper::observation_space() const { return impl_->observation_space; }
const Space& SafetyWrapper::action_space() const { return impl_->action_space; }
const SafetyStep& SafetyWrapper::last_step() const { return impl_->last; }
const TrainerCounters& SafetyWrapper::counters() const {
  return impl_->run ? impl_->run->counters() : impl_->final_counters;
}
const std::filesystem::path& SafetyWrapper::folder() const { return impl_->folder; }
bool SafetyWrapper::ended() const {
  return impl_->pause == Impl::Pause::ended || (impl_->pause == Impl::Pause::episode_end && !impl_->within_budget());
}

void SafetyWrapper::Impl::throw_ended() {
  if (error) std::rethrow_exception(error);
  if (!failure_raised) {
    failure_raised = true;
    if (result->environment_failure) std::rethrow_exception(result->environment_failure);
    if (result->callback_failure) std::rethrow_exception(result->callback_failure);
  }
  const RunSummary& s = result->summary;
  throw UserError("the safety wrapper's run has ended (" + to_string(s.status) +
                  (s.message.empty() ? "" : ": " + s.message) + "); its run folder is '" + result->folder.string() +
                  "'");
}

void SafetyWrapper::reset(uint64_t, std::span<float> observation) {
  Impl& w = *impl_;
  if (w.pause == Pause::ended) w.throw_ended();
  if (w.steps_in_episode > 0 && !w.episode_over())
    throw UserError("reset() in the middle of a forward episode (" + std::to_string(w.steps_in_episode) +
                    " steps): the safety wrapper ends episodes itself, at the horizon, a terminal state or an early "
                    "abort; step() says which (terminated or truncated)");
  if (w.pause == Pause::learn) {  // the reset phase and any hard reset run now, to the episode's end
    w.run_until_pause();
    if (w.pause == Pause::ended) w.throw_ended();
  }
  const std::span<const float> start = w.run->observation();
  std::copy(start.begin(), start.end(), observation.begin());
  w.started = true;
  w.steps_in_episode = 0;
  w.last = SafetyStep{};
}

StepResult SafetyWrapper::step(const Action& action, std::span<float> observation) {
  Impl& w = *impl_;
  if (w.pause == Pause::ended) w.throw_ended();
  if (!w.started) throw UserError("step() before reset(): call reset() for the first observation");
  if (w.last.terminated || w.last.truncated)
    throw UserError("step() after the forward episode ended (terminated or truncated): call reset()");
  w.action = action;
  w.action_queued = true;
  w.run_until_pause();
  if (w.action_queued) w.throw_ended();          // the run ended before it took the action
  if (w.pause == Pause::ended) w.throw_ended();  // it failed in the step, or a stall ended it
  ++w.steps_in_episode;
  StepResult out;
  w.read_step(observation, out);
  return out;
}

void SafetyWrapper::Impl::read_step(std::span<float> observation, StepResult& out) {
  const TrainerCounters& now = run->counters();
  last = SafetyStep{};
  last.executed = now.forward_steps > at_action.forward_steps;
  last.early_abort = now.early_aborts > at_action.early_aborts;
  last.simulation_failure =
      !last.executed && !last.early_abort && now.simulation_failures > at_action.simulation_failures;
  last.reset_steps = now.reset_steps - at_action.reset_steps;
  last.hard_resets = now.hard_resets - at_action.hard_resets;
  if (last.executed) {  // paused to learn from it, before anything else of the episode
    const ForwardTransition& t = seen.front();
    out = forward_result;
    out.reward = t.reward;
    last.terminated = t.terminal;
    last.truncated = !t.terminal && phase_steps >= horizon;
    std::copy(t.next_observation.begin(), t.next_observation.end(), observation.begin());
  } else if (last.early_abort && seen_count > 0) {  // the paper's transition: the episode goes on from there
    const ForwardTransition& t = seen[seen_count - 1];
    last.teleported = true;
    out.reward = t.reward;
    std::copy(t.next_observation.begin(), t.next_observation.end(), observation.begin());
  } else {  // vetoed (lnt protocol) or not simulated: a truncation where it was proposed
    last.truncated = true;
    std::copy(taken_at.begin(), taken_at.end(), observation.begin());
  }
}

const RunResult& SafetyWrapper::close() {
  Impl& w = *impl_;
  if (w.pause != Pause::ended) {
    w.closing = true;
    w.run_until_pause();
  }
  if (w.thread.joinable()) w.thread.join();
  if (w.error) std::rethrow_exception(w.error);
  return *w.result;
}

}  // namespace lnt
