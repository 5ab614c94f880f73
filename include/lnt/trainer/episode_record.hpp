// What the trainer tells of its work: one forward episode and the reset that
// followed it, and the running totals over the whole run.
#pragma once

#include <cstdint>
#include <limits>

#include <nlohmann/json.hpp>

#include "lnt/core/agent.hpp"
#include "lnt/trainer/phase_record.hpp"

namespace lnt {

// What happened in one forward episode and the reset that followed it.
struct EpisodeRecord {
  int64_t episode = 0;                     // 1-based index of the forward episode.
  int64_t forward_steps = 0;               // Env steps taken by the forward agent.
  int64_t reset_steps = 0;                 // Env steps taken by the reset agent.
  double forward_return = 0.0;             // Sum of r_f over the forward phase.
  bool early_abort = false;                // The forward phase ended by a vetoed action.
  bool aborted_by_reset_critic = false;    // The reset critics vetoed it (Q_reset below Q_min).
  bool aborted_by_failure_critic = false;  // The failure critic vetoed it (Q_fail above epsilon); both may.
  int64_t abort_to_fall_steps = -1;        // After an early abort: reset steps to the first fall (entry into an
                                           // irreversible state) of the reset phase; -1: it did not fall.
  bool terminated = false;                 // The environment reached a terminal state.
  bool reset_attempted = false;            // A reset phase ran (lnt mode only).
  bool reset_succeeded = false;            // It ended in the reset set, or by a hand-back.
  bool handed_back = false;                // The reset phase ended by a hand-back (TrainerConfig::hand_back).
  bool gave_up = false;                    // The reset phase ended after give_up_after steps in irreversible states.
  int64_t stabilise_steps = 0;  // Reset-phase steps that took the action of lowest Q_fail (failure.stabilise_steps).
  bool hard_reset = false;      // A hard reset followed this episode.
  double forward_loss = 0.0;    // Mean forward critic loss over the forward phase (NaN if no update).
  double reset_loss = 0.0;      // Mean reset critic loss over the reset phase (NaN if no update).
  const char* simulation_failure = nullptr;  // What went wrong, if a step could not be simulated.
  bool stall_hard_reset = false;             // The hard reset answered stall_limit episodes in a row without a step.
  PhaseRecord forward_phase;                 // The phases' records (phases.csv); reset_phase.ran: a reset phase ran.
  PhaseRecord reset_phase;
};

// Running mean of update losses over one phase (EpisodeRecord::forward_loss,
// reset_loss); NaN when nothing was updated.
struct LossMean {
  double sum = 0.0;
  int64_t n = 0;
  void add(const UpdateStats& s) {
    if (s.updated) {
      sum += s.loss;
      ++n;
    }
  }
  double value() const { return n ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
};

// Running totals over the whole run.
struct TrainerCounters {
  int64_t env_steps = 0;
  int64_t forward_steps = 0;
  int64_t reset_steps = 0;
  int64_t episodes = 0;
  int64_t empty_episodes = 0;          // Episodes that took no env step (a veto in the reset set, lnt protocol): no
                                       // forward episode in any per-episode figure.
  int64_t first_step_vetoes = 0;       // Forward episodes vetoed before their first step (no forward practice).
  int64_t full_episodes = 0;           // Forward episodes that ran all T steps.
  int64_t early_aborts = 0;            // Forward episodes ended by a veto, of the reset critics or the failure critic.
  int64_t aborts_by_reset_critic = 0;  // Early aborts the reset critics voted for.
  int64_t aborts_by_failure_critic = 0;  // Early aborts the failure critic voted for (both may vote for one).
  int64_t post_abort_falls = 0;          // Reset phases after an early abort that fell.
  int64_t reset_phase_falls = 0;         // Entries into an irreversible state during reset phases.
  int64_t reset_attempts = 0;
  int64_t reset_successes = 0;
  int64_t stepped_reset_phases = 0;     // Reset phases that took at least one env step.
  int64_t stepped_reset_successes = 0;  // Of those, the ones that reached the reset set (or handed back).
  int64_t hard_resets = 0;
  int64_t irreversible_visits = 0;  // Entries into an irreversible state.
  int64_t terminations = 0;         // Terminal states reached.
  int64_t simulation_failures = 0;  // Steps the environment could not simulate (each ends in a hard reset).
  int64_t stall_hard_resets = 0;    // Hard resets after stall_limit episodes without a step, away from the start.
  int64_t hand_backs = 0;           // Reset phases ended by a hand-back (TrainerConfig::hand_back).
  int64_t stabilise_steps = 0;      // Reset-phase steps that took the action of lowest Q_fail.
  int64_t stalled_episodes_in_a_row = 0;
  double lifetime_forward_reward = 0;  // Sum of r_f over every env step of either phase.
};

// What a counter an older checkpoint or summary.json lacks is read as.
enum class MissingCounter {
  required,      // Every lnt wrote it: its absence is an error.
  zero,          // It counts something an older lnt never did (or never counted apart): 0.
  not_measured,  // An older lnt did it without counting it: -1, "not measured", and not written back.
};

// Every counter, once: its key, its member and how an older file that lacks it reads.
// A new counter is one member above and one line here.
template <class Counters, class Visit>
void visit_counters(Counters& c, Visit&& visit) {
  using M = MissingCounter;
  visit("env_steps", c.env_steps, M::required);
  visit("forward_steps", c.forward_steps, M::required);
  visit("reset_steps", c.reset_steps, M::required);
  visit("episodes", c.episodes, M::required);
  visit("empty_episodes", c.empty_episodes, M::not_measured);
  visit("first_step_vetoes", c.first_step_vetoes, M::zero);
  visit("full_episodes", c.full_episodes, M::zero);
  visit("early_aborts", c.early_aborts, M::required);
  visit("aborts_by_reset_critic", c.aborts_by_reset_critic, M::zero);  // read as early_aborts (counters_from_json)
  visit("aborts_by_failure_critic", c.aborts_by_failure_critic, M::zero);
  visit("post_abort_falls", c.post_abort_falls, M::zero);
  visit("reset_phase_falls", c.reset_phase_falls, M::zero);
  visit("reset_attempts", c.reset_attempts, M::required);
  visit("reset_successes", c.reset_successes, M::required);
  visit("stepped_reset_phases", c.stepped_reset_phases, M::not_measured);
  visit("stepped_reset_successes", c.stepped_reset_successes, M::not_measured);
  visit("hard_resets", c.hard_resets, M::required);
  visit("irreversible_visits", c.irreversible_visits, M::required);
  visit("terminations", c.terminations, M::required);
  visit("simulation_failures", c.simulation_failures, M::required);
  visit("stall_hard_resets", c.stall_hard_resets, M::required);
  visit("hand_backs", c.hand_backs, M::zero);
  visit("stabilise_steps", c.stabilise_steps, M::zero);
  visit("stalled_episodes_in_a_row", c.stalled_episodes_in_a_row, M::required);
  visit("lifetime_forward_reward", c.lifetime_forward_reward, M::required);
}

// Every counter by its key; a not-measured one (-1) is left out, as an older lnt left it.
void to_json(nlohmann::json& j, const TrainerCounters& c);
// Counters as a checkpoint or a summary.json holds them, an older one's included (visit_counters
// says how each missing key reads). Throws nlohmann::json::exception when a required key is missing.
void from_json(const nlohmann::json& j, TrainerCounters& c);

// Count one more, unless the counter is -1, "not measured": an older checkpoint did not have it.
inline void count_if_measured(int64_t& counter) {
  if (counter >= 0) ++counter;
}

// The same as a value: from_json.
TrainerCounters counters_from_json(const nlohmann::json& counters);

}  // namespace lnt
