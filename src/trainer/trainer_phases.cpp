// The trainer's phase records (phases.csv) and the paper protocol's teleport transition.
#include <algorithm>
#include <limits>

#include "lnt/trainer/trainer.hpp"

namespace lnt {

void Trainer::begin_phase(PhaseRecord& phase) const {
  phase.ran = true;
  phase.start_step = counters_.env_steps;
  phase.began_fallen = in_irreversible_;
}

void Trainer::note_end_state(PhaseRecord& phase) const {
  if (!state_variables_) return;
  const size_t n = std::min(state_variables_->state_variable_names().size(), kMaxStateVariables);
  state_variables_->state_variables(std::span<double>(phase.end_state.data(), n));
  phase.end_state_size = static_cast<int64_t>(n);
}

void Trainer::store_teleport_transition(const EpisodeRecord& record) {
  // the public code's SafetyWrapper: the vetoed action "led" to the state after the reset phase (or the hard
  // reset), with the forward reward of the reset phase's last step, and the forward episode goes on
  if (config_.protocol != Protocol::paper || !record.early_abort || record.reset_steps == 0) return;
  if (record.simulation_failure) return;  // the state after it is lost
  forward_.observe({abort_observation_, vetoed_action_, last_step_reward_, observation_, /*terminal=*/false});
}

void Trainer::end_reset_phase(EpisodeRecord& record) {
  PhaseRecord& phase = record.reset_phase;
  phase.steps = record.reset_steps;
  if (phase.steps > 0) {
    count_if_measured(counters_.stepped_reset_phases);
    if (record.reset_succeeded) count_if_measured(counters_.stepped_reset_successes);
  }
  phase.outcome = record.simulation_failure ? PhaseOutcome::simulation_failure
                  : record.terminated       ? PhaseOutcome::terminated
                  : record.handed_back      ? PhaseOutcome::handed_back
                  : record.reset_succeeded  ? (phase.steps > 0 ? PhaseOutcome::reached : PhaseOutcome::already_there)
                  : record.gave_up          ? PhaseOutcome::gave_up
                  : in_irreversible_        ? PhaseOutcome::fell
                                            : PhaseOutcome::failed;
  if (phase.steps == 0) phase.discounted_reset_return = std::numeric_limits<double>::quiet_NaN();
  note_end_state(phase);
}

}  // namespace lnt
