// Callbacks: a run's periodic work as composable objects. A run calls each of
// its callbacks on every env step, at every deployed evaluation and after every
// episode (with its record); any call may stop the run by returning false. The
// run's own evaluation, checkpoints, progress lines and records are callbacks
// too (run.cpp), so a user's sees what they see, in the order below:
//
//   on_run_start                          once per process (a resumed run's too)
//   on_step            every env step     (false: the run stops after this episode)
//   on_evaluation      each periodic deployed evaluation, after its episode
//   on_episode         after every episode (its evaluation's call comes first)
//   on_checkpoint      after each checkpoint is written (the periodic ones, those a callback asked
//                      for, the last one)
//   on_run_end         once per process, with the summary (the final evaluation in it)
//
// A checkpoint comes after every callback has had the episode's calls, and keeps
// each callback's state(): a resumed run gets the same calls, with the same
// state, as a run never stopped. A callback that throws ends the run, failed,
// with its summary (CallbackError names the callback and the env step); the
// last checkpoint before is kept.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/agent.hpp"
#include "lnt/trainer/episode_record.hpp"
#include "lnt/trainer/evaluation.hpp"
#include "lnt/trainer/step_event.hpp"

namespace lnt {

struct ExperimentConfig;
struct RunSummary;
class CallbackList;

// What a callback sees of its run, and what it may ask of it.
class RunContext {
 public:
  // The run's pieces (the run builds this).
  RunContext(const ExperimentConfig& config, const TrainerCounters& counters, Agent* forward,
             std::filesystem::path folder, bool resumed);

  const ExperimentConfig& config() const { return config_; }       // The resolved config.
  const std::filesystem::path& folder() const { return folder_; }  // The run folder.
  const TrainerCounters& counters() const { return counters_; }    // Env steps, episodes, hard resets, ...
  bool resumed() const { return resumed_; }                        // This process continues a run from its checkpoint.
  // The forward agent: act(observation, /*explore=*/false, action) is the deployed policy. Between
  // episodes (on_evaluation, on_episode, on_checkpoint, on_run_end) no update runs and it may act;
  // in on_step an update of it may be running on the other thread.
  Agent& forward_agent() const { return *forward_; }
  // The observation of the run's current state: between episodes, where the next forward episode starts
  // (after the reset phase or the hard reset); zeros before a fresh run's first episode.
  std::span<const float> observation() const {
    return observation_ ? std::span<const float>(*observation_) : std::span<const float>();
  }
  // The deployed evaluation of the episode being reported, if one ran after it (set before on_evaluation).
  const std::optional<EvalResult>& evaluation() const { return evaluation_; }

  // Ask for a checkpoint after this episode's calls (a new latest generation, which `export_run`,
  // `load_trained_run` and a resume read); on_checkpoint follows it.
  void request_checkpoint() { checkpoint_requested_ = true; }

  // --- for the run that owns the context
  // Where observation() reads (the trainer's).
  void observe_from(const std::vector<float>* observation) { observation_ = observation; }
  // A deployed evaluation has run: it is the episode's, and every callback of `callbacks` hears of it.
  void publish_evaluation(const EvalResult& result, CallbackList& callbacks);
  // A new episode is being reported: it has no evaluation yet, no checkpoint asked for.
  void begin_episode() {
    evaluation_.reset();
    checkpoint_requested_ = false;
  }
  bool checkpoint_requested() const { return checkpoint_requested_; }
  // Asked by a callback that returned false; the first one's name is kept.
  void request_stop(const std::string& by, const std::string& call);
  bool stop_requested() const { return !stopped_by_.empty(); }
  // "callback 'NAME' (on_evaluation)": who asked for the stop.
  const std::string& stopped_by() const { return stopped_by_; }

 private:
  const ExperimentConfig& config_;
  const TrainerCounters& counters_;
  Agent* forward_;
  const std::vector<float>* observation_ = nullptr;
  std::filesystem::path folder_;
  bool resumed_;
  bool checkpoint_requested_ = false;
  std::optional<EvalResult> evaluation_;
  std::string stopped_by_;
};

// A run's callback: override the calls it needs. Each returns true to go on, false to stop the
// run (after the episode: status "stopped", checkpointed; `lnt train --resume` goes on).
class Callback {
 public:
  virtual ~Callback() = default;
  // Its name in messages and in the checkpoint's record of its state.
  virtual std::string name() const { return "callback"; }
  virtual void on_run_start(RunContext&) {}
  virtual bool on_step(RunContext&, const StepEvent&) { return true; }
  virtual bool on_evaluation(RunContext&, const EvalResult&) { return true; }
  virtual bool on_episode(RunContext&, const EpisodeRecord&) { return true; }
  virtual void on_checkpoint(RunContext&) {}
  virtual void on_run_end(RunContext&, const RunSummary&) {}
  // What it must remember across a resume (null: nothing), and its restoration.
  virtual nlohmann::json state() const { return nullptr; }
  virtual void load_state(const nlohmann::json&) {}
};

// Callbacks called in order, as one: every one gets each call (one returning false does not
// keep the others from theirs), and the first that asked for the stop is named.
class CallbackList : public Callback {
 public:
  CallbackList() = default;
  explicit CallbackList(std::vector<std::shared_ptr<Callback>> callbacks) : callbacks_(std::move(callbacks)) {}
  void add(std::shared_ptr<Callback> callback) { callbacks_.push_back(std::move(callback)); }
  const std::vector<std::shared_ptr<Callback>>& callbacks() const { return callbacks_; }

  std::string name() const override { return "callbacks"; }
  void on_run_start(RunContext& run) override;
  bool on_step(RunContext& run, const StepEvent& step) override;
  bool on_evaluation(RunContext& run, const EvalResult& result) override;
  bool on_episode(RunContext& run, const EpisodeRecord& record) override;
  void on_checkpoint(RunContext& run) override;
  void on_run_end(RunContext& run, const RunSummary& summary) override;
  // [{"name": ..., "state": ...}] in order; load_state gives each its own back (by position and name).
  nlohmann::json state() const override;
  void load_state(const nlohmann::json& state) override;
  // load_state, returning the names of the callbacks that found no state of theirs (at their
  // position, under their name) and start afresh.
  std::vector<std::string> restore(const nlohmann::json& state);

 private:
  std::vector<std::shared_ptr<Callback>> callbacks_;
};

// Stop the run once the mean deployed return of the last `last_k` periodic evaluations is at least
// `threshold` (Stable-Baselines3's StopTrainingOnRewardThreshold, over lnt's last-k mean).
class StopOnReturn : public Callback {
 public:
  explicit StopOnReturn(double threshold, int last_k = 5);
  std::string name() const override { return "stop_on_return"; }
  bool on_evaluation(RunContext& run, const EvalResult& result) override;
  nlohmann::json state() const override;
  void load_state(const nlohmann::json& state) override;
  // The mean of the returns it holds (at most last_k), or nullopt before the first evaluation.
  std::optional<double> last_k_mean() const;

 private:
  double threshold_;
  int last_k_;
  std::deque<double> returns_;
};

}  // namespace lnt
