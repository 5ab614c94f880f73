// The safety wrapper: Leave No Trace around a forward learner that is not lnt's (the paper's own
// SafetyWrapper design). It is an Environment: the caller's learner proposes an action with step();
// the wrapper's reset agent (the config's [reset] and [lnt]) vetoes it under the abort rule, runs the
// reset phases and learns from them, counts reset attempts and calls hard resets, and hands back what
// the forward learner should see. Inside, it is an lnt run whose forward agent is the caller: the
// trainer's own loop, on a thread of its own that runs only while the caller waits in step() or
// reset(), so there is one implementation of the protocol, and the wrapper writes the run folder
// (config, progress.csv, phases.csv, summary.json, the reset agent's checkpoints) and resumes from it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <span>

#include "lnt/config/config.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/run/run.hpp"
#include "lnt/trainer/evaluation.hpp"

namespace lnt {

// What one step() did, beside the StepResult it returns.
struct SafetyStep {
  bool executed = false;     // The action was taken in the environment.
  bool early_abort = false;  // The reset critics vetoed it: it was never taken, a reset phase ran instead.
  // Under lnt.protocol = "paper": after the early abort, the returned observation is where the reset phase
  // (or a hard reset) left the system and the reward its last step's; the forward episode goes on (the
  // paper's transition). Under "lnt": the step is a truncation at the observation where it was vetoed, with
  // reward 0, and no learner should store it (it was never taken).
  bool teleported = false;
  bool terminated = false;          // The step reached a terminal state.
  bool truncated = false;           // The forward episode ended without a terminal state: call reset() next.
  bool simulation_failure = false;  // The environment could not simulate the step (a truncation; hard reset).
  int64_t reset_steps = 0;          // Env steps of the reset phases that ran before step() returned.
  int64_t hard_resets = 0;          // Hard resets called before step() returned (0 or 1).
};

// How a safety wrapper runs.
struct SafetyWrapperOptions {
  // The caller's deployed (greedy) policy: with it the run evaluates it every run.eval_every_steps and at
  // the end, as lnt train evaluates its forward agent (progress.csv's eval_* columns, the summary's final
  // evaluation); without it, only the idle policy is evaluated. Called between steps, on the wrapper's thread.
  PolicyFunction policy;
  // Continue the run of this folder from its last checkpoint (the reset agent, the trainer's counters and
  // generator, the environment); the caller restores its own learner.
  std::filesystem::path resume;
  bool overwrite = false;                            // Reuse a run folder that already holds a run.
  bool plots = false;                                // Write plots/ when the run ends.
  std::ostream* log = nullptr;                       // Messages (default: std::cerr); no progress lines.
  std::vector<std::shared_ptr<Callback>> callbacks;  // The run's callbacks (run/callbacks.hpp), as lnt train's.
};

class SafetyWrapper : public Environment {
 public:
  // Build the run of `config` (its env, reset agent, [lnt] settings and run folder) and place the system at
  // its start. Throws ConfigError for a config the wrapper cannot run: lnt.hand_back and an enabled [failure]
  // need lnt's forward agent inside the reset phase. Under lnt.share_experience the reset agent learns from
  // the forward steps too; the caller's learner learns from its own steps only.
  explicit SafetyWrapper(const ExperimentConfig& config, SafetyWrapperOptions options = {});
  // Close the run (close()).
  ~SafetyWrapper() override;
  SafetyWrapper(const SafetyWrapper&) = delete;
  SafetyWrapper& operator=(const SafetyWrapper&) = delete;

  const Space& observation_space() const override;
  const Space& action_space() const override;
  // The observation the next forward episode starts from: after the first call, only once step() ended an
  // episode (terminated or truncated); a second call before a step gives the same one. The reset phase and
  // any hard reset ran already; `seed` is not used (the run's generator draws the starts). Throws UserError
  // in the middle of an episode: the wrapper ends episodes itself (horizon, terminal state, early abort).
  void reset(uint64_t seed, std::span<float> observation) override;
  // Propose `action` at the current observation: see SafetyStep and last_step(). Throws UserError once the run
  // has ended (run.total_steps reached, a stall, a callback's stop, close()), and the run's error when it
  // failed (an EnvironmentError, a NumericalError, a callback's), after its run folder is written.
  StepResult step(const Action& action, std::span<float> observation) override;
  // What the latest step() did.
  const SafetyStep& last_step() const;
  // The run's counters now: env steps of both phases, early aborts, reset steps, hard resets, ...
  const TrainerCounters& counters() const;
  // The run folder.
  const std::filesystem::path& folder() const;
  // Whether the run has ended (its summary.json written).
  bool ended() const;
  // End the run: at an episode's end with its last evaluation and checkpoint (a resume goes on from there);
  // inside one, without them (RunAbandoned: the last periodic checkpoint is kept). Writes summary.json and
  // returns the run's result; later calls return it again.
  const RunResult& close();

  struct Impl;  // safety_wrapper.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lnt
