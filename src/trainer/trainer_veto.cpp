// The trainer's early aborts: which critics the veto reads, who vetoes a
// forward action, and whether the reset agent could take over.
#include "lnt/trainer/trainer.hpp"

namespace lnt {

void Trainer::query_reset_critics(const Action& action) {
  Stopwatch time(timing(&TrainerProfile::query));
  if (reset_targets_)
    reset_targets_->target_q_values(observation_, action, q_values_);
  else
    reset_critics_->q_values(observation_, action, q_values_);
}

bool Trainer::vetoed(const Action& action) {
  query_reset_critics(action);
  return should_abort(config_.abort_rule, q_values_, config_.q_min);
}

Trainer::Veto Trainer::veto(const Action& action) {
  Veto veto;
  veto.by_reset = vetoed(action);
  if (failure_) veto.by_failure = failure_->vetoes(observation_, action, at_reset_state_, counters_.env_steps);
  return veto;
}

bool Trainer::recoverable() {
  if (!config_.abort_only_if_recoverable) return true;
  {
    Stopwatch time(timing(&TrainerProfile::act));
    reset_->act(observation_, /*explore=*/false, reset_action_);
  }
  return !vetoed(reset_action_);
}

bool Trainer::forward_may_go_on() {
  {
    Stopwatch time(timing(&TrainerProfile::act));
    forward_.act(observation_, /*explore=*/true, forward_action_);
  }
  forward_action_pending_ = !veto(forward_action_).any();
  return forward_action_pending_;
}

bool Trainer::forward_action_vetoed(EpisodeRecord& record) {
  if (forward_action_pending_) {  // after a hand-back, the action that passed the abort rule is taken as it is
    forward_action_pending_ = false;
    return false;
  }
  {
    Stopwatch time(timing(&TrainerProfile::act));
    forward_.act(observation_, /*explore=*/true, forward_action_);
  }
  if (!reset_) return false;
  const Veto veto = this->veto(forward_action_);
  // the phase record's spreads, only where they are kept: at the first proposal and at a veto
  if (record.forward_steps == 0) record.forward_phase.q_first = QSpread::of(q_values_);
  if (!veto.any()) return false;
  const QSpread at_veto = record.forward_steps == 0 ? record.forward_phase.q_first : QSpread::of(q_values_);
  if (!recoverable()) return false;  // (it queries the critics again, at the reset agent's action)
  record.forward_phase.q_veto = at_veto;
  if (config_.protocol == Protocol::paper) {
    vetoed_action_ = forward_action_;
    std::copy(observation_.begin(), observation_.end(), abort_observation_.begin());
  }
  record.early_abort = true;
  record.aborted_by_reset_critic = veto.by_reset;
  record.aborted_by_failure_critic = veto.by_failure;
  ++counters_.early_aborts;
  counters_.aborts_by_reset_critic += veto.by_reset;
  counters_.aborts_by_failure_critic += veto.by_failure;
  if (on_early_abort_) on_early_abort_(env_);
  return true;
}

}  // namespace lnt
