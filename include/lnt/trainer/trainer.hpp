// The Leave No Trace trainer: Algorithm 1 (joint training of a forward and a
// reset agent with early aborts and hard resets after N failed reset attempts),
// with the baselines status quo and forward-only as modes of the same loop.
// Its settings, records and profile have headers of their own; the updates
// after each step are the UpdateScheduler's, the failure critic's veto the FailureVeto's.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/core/failure_estimator.hpp"
#include "lnt/core/state_variables.hpp"
#include "lnt/core/target_critics.hpp"
#include "lnt/trainer/control_clock.hpp"
#include "lnt/trainer/episode_record.hpp"
#include "lnt/trainer/failure_veto.hpp"
#include "lnt/trainer/reset_attempts.hpp"
#include "lnt/trainer/step_event.hpp"
#include "lnt/trainer/trainer_config.hpp"
#include "lnt/trainer/trainer_profile.hpp"
#include "lnt/trainer/update_scheduler.hpp"

namespace lnt {

// Runs Algorithm 1 on one environment with a forward agent and, in lnt mode,
// a reset agent and optionally a failure estimator. It holds references: the
// caller owns env, agents and estimator.
class Trainer {
 public:
  // `reset_agent` must be non-null in lnt mode and is ignored otherwise.
  // `failure` (lnt mode only) learns from every env step and vetoes, next to
  // the reset critics, forward actions it expects to fail (config.failure).
  Trainer(const TrainerConfig& config, Environment& env, Agent& forward_agent, Agent* reset_agent, uint64_t seed,
          FailureEstimator* failure = nullptr);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // One forward episode, then the reset phase or hard reset its mode calls for.
  EpisodeRecord run_episode();

  const TrainerCounters& counters() const { return counters_; }
  // The observation of the current state: between episodes, where the next forward episode starts (after
  // the reset phase or the hard reset). The vector stays the same object for the trainer's life.
  const std::vector<float>& observation() const { return observation_; }
  const TrainerConfig& config() const { return config_; }
  // True once stall_limit episodes in a row took no env step (every first
  // forward action vetoed) at the start itself, right after a hard reset:
  // training cannot make progress. Away from the start, such a stall is
  // answered with a hard reset instead.
  bool stalled() const { return counters_.stalled_episodes_in_a_row >= config_.stall_limit; }

  // The real-time loop's control clock (lnt.real_time_hz > 0), or nullptr.
  ControlClock* control_clock() { return clock_ ? &*clock_ : nullptr; }
  const ControlClock* control_clock() const { return clock_ ? &*clock_ : nullptr; }

  // Add the loop's timings to `profile` from now on (nullptr: stop); it must outlive the trainer's use of it.
  void profile(TrainerProfile* profile);

  // Called at every early abort, with the environment in the state where the
  // forward action was vetoed (a heat map of aborts looks at it there).
  void on_early_abort(std::function<void(const Environment&)> listener) { on_early_abort_ = std::move(listener); }
  // Called after every env step the environment answered (a failed one included), before anything
  // learns from it (a run's callbacks look at each step through it).
  void on_step(std::function<void(const StepEvent&)> listener) { on_step_ = std::move(listener); }

  // Counters, reset-attempt count and generator state, for checkpoints.
  nlohmann::json state() const;
  void load_state(const nlohmann::json& state);

 private:
  // The checkpointed members, each named once for state() and load_state(): visit(key, member)
  // for those every checkpoint has, visit(key, member, fallback) for those older ones lack.
  template <class Self, class Visit>
  static void visit_state(Self& self, Visit&& visit);

  void hard_reset();
  void step_forward_phase(EpisodeRecord& record);
  // What follows the forward phase in this mode (the reset phase in lnt
  // mode); returns whether a hard reset is due.
  bool after_forward_phase(EpisodeRecord& record);
  void step_reset_phase(EpisodeRecord& record);
  // One step of the reset phase: a steering step after the failure critic's
  // abort, or the reset agent's; false when the step could not be simulated
  // or reached a terminal state.
  bool take_reset_step(EpisodeRecord& record, bool& steering, LossMean& loss);
  // Episodes in a row without an env step: the reset agent's idle update,
  // and a hard reset after stall_limit of them away from the start.
  void note_stall(EpisodeRecord& record, bool took_a_step);
  // Propose the forward action (or take the one that passed at a hand-back);
  // true when the reset critics veto it: an early abort, counted.
  bool forward_action_vetoed(EpisodeRecord& record);
  // Count an executed step; true when it entered an irreversible state (a fall).
  bool note_visit(const StepResult& result);
  void note_failure(EpisodeRecord& record, const StepResult& result);
  // Whether the reset critics' values of `action` at the current state fail
  // the abort rule (Q_reset below Q_min, as the ensemble votes); the values stay in q_values_.
  bool vetoed(const Action& action);
  // The reset critics' values of `action` at the current state into q_values_: the target
  // critics under the paper's protocol, the online ones otherwise.
  void query_reset_critics(const Action& action);
  // A phase's first record fields, at the current state.
  void begin_phase(PhaseRecord& phase) const;
  // The task's state variables at the current state into `phase` (environments with the facet).
  void note_end_state(PhaseRecord& phase) const;
  // The reset phase's outcome and the counters of reset phases that took a step.
  void end_reset_phase(EpisodeRecord& record);
  // Paper protocol: the forward agent stores (s, a_vetoed, r, s_after_reset, not terminal).
  void store_teleport_transition(const EpisodeRecord& record);
  // Who vetoes `action` at the current state: the reset critics, and the
  // failure critic once it may, outside the reset set.
  struct Veto {
    bool by_reset = false, by_failure = false;
    bool any() const { return by_reset || by_failure; }
  };
  Veto veto(const Action& action);
  // Both agents (and the failure critic) learn from a step taken with `action`
  // by `mine`, the agent in control; returns the stats of mine's update.
  UpdateStats learn_from_step(Agent& mine, const Action& action, const StepResult& result);
  // Whether the reset agent's own best action at the current state passes the
  // abort rule (always true unless abort_only_if_recoverable).
  bool recoverable();
  // Whether the forward agent's proposed action at the current state passes
  // the abort rule; if so it is kept in forward_action_ for the next episode.
  bool forward_may_go_on();
  // env_.step into next_observation_, timed and guarded: an exception from the environment, or (under
  // non_finite = stop) a value that is not finite, becomes an EnvironmentError naming the env step and
  // phase; under simulation_failure a value that is not finite is a simulation failure.
  StepResult step_environment(const Action& action);
  // "env step N (forward phase of episode E)".
  std::string step_context() const;
  // The reset agent's reward for a step: its reset reward, and the terminal reset value at a terminal state.
  double reset_task_reward(const StepResult& result) const;
  // The reset agent's transition for a step, whoever took it.
  Transition reset_transition(const Action& action, const StepResult& result) const;
  // The slot of `field` in the attached profile, or nullptr.
  double* timing(double TrainerProfile::*field) const { return profile_slot(profile_, field); }

  TrainerConfig config_;
  Environment& env_;
  Agent& forward_;
  Agent* reset_;
  std::mt19937_64 rng_;
  ResetAttempts attempts_;
  TrainerCounters counters_;
  std::optional<FailureVeto> failure_;  // Set when the trainer is given a failure estimator.
  UpdateScheduler updates_;
  CriticValues* reset_critics_ = nullptr;            // The reset agent's critics (its CriticValues facet).
  TargetCritics* reset_targets_ = nullptr;           // The reset agent's target critics (paper protocol).
  const StateVariables* state_variables_ = nullptr;  // The environment's facet, if it has one.

  bool started_ = false;
  const char* phase_ = "forward";        // The phase now running, for messages.
  bool at_reset_state_ = true;           // The current state is in S_reset.
  bool in_irreversible_ = false;         // The current state is irreversible.
  bool fresh_start_ = true;              // No env step since the last hard reset (or the initial placement).
  bool forward_action_pending_ = false;  // forward_action_ passed the abort rule at a hand-back: take it next.
  std::vector<float> observation_;
  std::vector<float> next_observation_;
  std::vector<float> q_values_;
  Action forward_action_;
  Action reset_action_;
  Action vetoed_action_;                  // Paper protocol: the vetoed action, for the teleport transition.
  std::vector<float> abort_observation_;  // Paper protocol: where it was vetoed.
  double last_step_reward_ = 0.0;         // Forward reward of the latest env step (the teleport's r).
  double reset_discount_weight_ = 1.0;    // gamma^t of the reset phase's step t.
  std::function<void(const Environment&)> on_early_abort_;
  std::function<void(const StepEvent&)> on_step_;
  TrainerProfile* profile_ = nullptr;
  std::optional<ControlClock> clock_;  // With lnt.real_time_hz > 0.
};

}  // namespace lnt
