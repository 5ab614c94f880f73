// The Leave No Trace training loop (Algorithm 1 of the spec).
#include "lnt/trainer/trainer.hpp"

#include <exception>
#include <stdexcept>
#include <string>

#include "lnt/core/error.hpp"

namespace lnt {

Trainer::Trainer(const TrainerConfig& config, Environment& env, Agent& forward_agent, Agent* reset_agent, uint64_t seed,
                 FailureEstimator* failure)
    : config_(config),
      env_(env),
      forward_(forward_agent),
      reset_(config.mode == Mode::lnt ? reset_agent : nullptr),
      rng_(seed),
      attempts_(config.reset_attempts),
      updates_(forward_agent, reset_, failure, config.parallel_updates) {
  if (config_.mode == Mode::lnt && reset_ == nullptr)
    throw std::invalid_argument("Trainer: lnt mode needs a reset agent");
  if (config_.horizon < 1) throw std::invalid_argument("Trainer: horizon must be >= 1");
  if (config_.mode == Mode::lnt && !is_set(config_.q_min))
    throw std::invalid_argument("Trainer: lnt mode needs q_min (resolve the config first)");
  if (failure && config_.mode != Mode::lnt)
    throw std::invalid_argument("Trainer: a failure estimator vetoes forward actions: lnt mode only");
  const auto obs_size = static_cast<size_t>(env_.observation_space().flat_size());
  observation_.assign(obs_size, 0.0f);
  next_observation_.assign(obs_size, 0.0f);
  forward_action_ = Action::for_space(env_.action_space());
  reset_action_ = Action::for_space(env_.action_space());
  vetoed_action_ = Action::for_space(env_.action_space());
  abort_observation_.assign(obs_size, 0.0f);
  if (reset_ && config_.mode == Mode::lnt) {
    reset_critics_ = facet<CriticValues>(*reset_);
    if (!reset_critics_)
      throw std::invalid_argument(
          "Trainer: the reset agent's critics veto forward actions, and this reset agent "
          "gives no critic values (CriticValues)");
    q_values_.assign(static_cast<size_t>(reset_critics_->ensemble_size()), 0.0f);
  }
  state_variables_ = dynamic_cast<const StateVariables*>(&env_);
  if (config_.mode == Mode::lnt && config_.protocol == Protocol::paper) {
    reset_targets_ = dynamic_cast<TargetCritics*>(reset_);
    if (!reset_targets_)
      throw std::invalid_argument(
          "Trainer: lnt.protocol = \"paper\" reads the reset agent's target critics, "
          "and this reset agent has none (TargetCritics)");
  }
  if (failure) failure_.emplace(config_.failure, *failure, env_.action_space());
  if (config_.real_time_hz > 0.0) clock_.emplace(config_.real_time_hz);
}

Trainer::~Trainer() = default;

void Trainer::profile(TrainerProfile* profile) {
  profile_ = profile;
  updates_.profile(profile);
  if (failure_) failure_->profile(profile);
}

void Trainer::hard_reset() {
  {
    Stopwatch time(timing(&TrainerProfile::env));
    try {
      env_.reset(rng_(), observation_);
    } catch (const std::exception& e) {
      std::throw_with_nested(EnvironmentError("hard reset after env step " + std::to_string(counters_.env_steps) +
                                              ": reset() threw: " + e.what()));
    }
  }
  if (const std::optional<NonFiniteValue> bad = non_finite_value(StepResult{}, observation_))
    throw EnvironmentError("hard reset after env step " + std::to_string(counters_.env_steps) + ": reset() returned " +
                           bad->describe());
  if (clock_) clock_->hold();  // a person puts the system back: the next step starts a new tick
  at_reset_state_ = true;
  in_irreversible_ = false;
  fresh_start_ = true;
  forward_action_pending_ = false;
  attempts_.clear();
}

bool Trainer::note_visit(const StepResult& result) {
  ++counters_.env_steps;
  fresh_start_ = false;
  counters_.lifetime_forward_reward += result.reward;
  last_step_reward_ = result.reward;
  const bool entered = result.irreversible && !in_irreversible_;
  if (entered) ++counters_.irreversible_visits;
  in_irreversible_ = result.irreversible;
  at_reset_state_ = result.reset_done;
  if (result.terminated) ++counters_.terminations;
  return entered;
}

void Trainer::note_failure(EpisodeRecord& record, const StepResult& result) {
  // nothing of the step is stored or learned from: its state cannot be trusted
  ++counters_.env_steps;
  ++counters_.simulation_failures;
  record.simulation_failure = result.failure;
}

UpdateStats Trainer::learn_from_step(Agent& mine, const Action& action, const StepResult& result) {
  // with shared experience, the agent not in control learns from the step too, relabelled for its task
  Agent* other = !config_.share_experience            ? nullptr
                 : &mine == &forward_                 ? reset_
                 : config_.forward_learns_reset_steps ? &forward_
                                                      : nullptr;
  for (Agent* agent : {&mine, other}) {
    if (agent == &forward_)  // the forward agent bootstraps through truncations, not through terminals
      forward_.observe({observation_, action, result.reward, next_observation_, result.terminated});
    else if (agent)
      reset_->observe(reset_transition(action, result));
  }
  if (failure_) failure_->observe(observation_, action, result, next_observation_);
  return updates_.update(mine, other, /*failure_too=*/true);
}

double Trainer::reset_task_reward(const StepResult& result) const {
  // a terminal state is worth staying in forever at the terminal reset value
  const double terminal = is_set(config_.terminal_reset_value) ? config_.terminal_reset_value : 0.0;
  return result.reset_reward + (result.terminated ? terminal : 0.0);
}

Transition Trainer::reset_transition(const Action& action, const StepResult& result) const {
  // the reset task ends when the reset set is reached, or at a terminal state
  return {observation_, action, reset_task_reward(result), next_observation_, result.reset_done || result.terminated};
}

EpisodeRecord Trainer::run_episode() {
  if (!started_) {
    hard_reset();  // The initial placement is not counted as a hard reset.
    started_ = true;
  }
  EpisodeRecord record;
  record.episode = ++counters_.episodes;
  const int64_t steps_before = counters_.env_steps;

  step_forward_phase(record);
  if (record.early_abort && record.forward_steps == 0) ++counters_.first_step_vetoes;
  if (record.forward_steps == config_.horizon) ++counters_.full_episodes;
  record.hard_reset = after_forward_phase(record);
  if (record.hard_reset) {
    ++counters_.hard_resets;
    hard_reset();
  }
  store_teleport_transition(record);
  const bool took_a_step = counters_.env_steps > steps_before;
  if (!took_a_step) count_if_measured(counters_.empty_episodes);
  note_stall(record, took_a_step);
  return record;
}

bool Trainer::after_forward_phase(EpisodeRecord& record) {
  if (record.simulation_failure) return true;  // the state is lost: only a hard reset can go on
  switch (config_.mode) {
    case Mode::status_quo:
      return true;
    case Mode::forward_only:
      return record.terminated;  // A terminal state leaves no choice.
    case Mode::lnt:
      if (record.terminated) return true;
      step_reset_phase(record);
      return record.terminated || record.simulation_failure != nullptr || attempts_.record(record.reset_succeeded);
  }
  return false;
}

void Trainer::note_stall(EpisodeRecord& record, bool took_a_step) {
  if (took_a_step) {
    counters_.stalled_episodes_in_a_row = 0;
    return;
  }
  ++counters_.stalled_episodes_in_a_row;
  if (reset_ && config_.update_when_idle) updates_.update(*reset_, nullptr);
  // stuck where a reset phase left the system: a person puts it back at the start
  if (counters_.stalled_episodes_in_a_row >= config_.stall_limit && !fresh_start_) {
    record.hard_reset = true;
    record.stall_hard_reset = true;
    ++counters_.hard_resets;
    ++counters_.stall_hard_resets;
    hard_reset();
    counters_.stalled_episodes_in_a_row = 0;
  }
}

void Trainer::step_forward_phase(EpisodeRecord& record) {
  LossMean loss;
  PhaseRecord& phase = record.forward_phase;
  begin_phase(phase);
  phase_ = "forward";
  for (int64_t t = 0; t < config_.horizon; ++t) {
    // early abort: the vetoed action is never executed; a truncation for the forward agent (lnt protocol)
    // or, after the reset phase, the teleport transition (paper protocol)
    if (forward_action_vetoed(record)) break;

    const StepResult result = step_environment(forward_action_);
    if (result.failure) {
      note_failure(record, result);
      break;
    }
    if (note_visit(result)) phase.fell = true;
    ++counters_.forward_steps;
    ++record.forward_steps;
    record.forward_return += result.reward;

    loss.add(learn_from_step(forward_, forward_action_, result));

    observation_.swap(next_observation_);
    if (result.terminated) {
      record.terminated = true;
      break;
    }
  }
  record.forward_loss = loss.value();
  phase.steps = record.forward_steps;
  phase.outcome = record.simulation_failure ? PhaseOutcome::simulation_failure
                  : record.terminated       ? PhaseOutcome::terminated
                  : record.early_abort      ? PhaseOutcome::aborted
                                            : PhaseOutcome::horizon;
  note_end_state(phase);
}

void Trainer::step_reset_phase(EpisodeRecord& record) {
  LossMean loss;
  record.reset_attempted = true;
  ++counters_.reset_attempts;
  PhaseRecord& phase = record.reset_phase;
  begin_phase(phase);
  phase_ = "reset";
  phase.attempt = attempts_.failed_in_a_row() + 1;
  phase.discounted_reset_return = 0.0;
  reset_discount_weight_ = 1.0;
  // lnt protocol: already in the reset set (e.g. aborted at the start state), nothing to undo;
  // the paper's code always takes a step first
  bool done = config_.protocol == Protocol::lnt && at_reset_state_;
  const bool may_hand_back = config_.hand_back && record.early_abort;
  // after the failure critic's veto: first steer away from the failure, until the risk is below epsilon / 2
  bool steering = record.aborted_by_failure_critic && failure_ && failure_->steers();
  int64_t irreversible_steps = 0;  // in a row, for give_up_after
  for (int64_t t = 0; t < config_.horizon && !done; ++t) {
    if (may_hand_back && t > 0 && forward_may_go_on()) {
      record.handed_back = true;
      ++counters_.hand_backs;
      done = true;
      break;
    }
    if (!take_reset_step(record, steering, loss)) break;
    done = at_reset_state_;
    irreversible_steps = in_irreversible_ ? irreversible_steps + 1 : 0;
    if (!done && config_.give_up_after > 0 && irreversible_steps >= config_.give_up_after) {
      record.gave_up = true;
      break;
    }
  }
  record.reset_succeeded = done && !record.terminated && !record.simulation_failure;
  if (record.reset_succeeded) ++counters_.reset_successes;
  record.reset_loss = loss.value();
  end_reset_phase(record);
}

bool Trainer::take_reset_step(EpisodeRecord& record, bool& steering, LossMean& loss) {
  if (steering) steering = failure_->keep_steering(observation_, record.stabilise_steps, forward_, *reset_, rng_);
  if (steering) {
    ++record.stabilise_steps;
    ++counters_.stabilise_steps;
  } else {
    Stopwatch time(timing(&TrainerProfile::act));
    reset_->act(observation_, config_.explore_in_reset || reset_->warming_up(), reset_action_);
  }
  const Action& action = steering ? failure_->steering_action() : reset_action_;
  if (record.reset_steps == 0) {  // what the reset critics expect of the phase, against what it earns
    query_reset_critics(action);
    record.reset_phase.q_first = QSpread::of(q_values_);
  }
  const StepResult result = step_environment(action);
  if (result.failure) {
    note_failure(record, result);
    return false;
  }
  const bool fell = note_visit(result);
  if (fell) record.reset_phase.fell = true;
  ++counters_.reset_steps;
  ++record.reset_steps;
  if (fell) {
    ++counters_.reset_phase_falls;
    if (record.early_abort && record.abort_to_fall_steps < 0) {
      record.abort_to_fall_steps = record.reset_steps;
      ++counters_.post_abort_falls;
    }
  }
  record.reset_phase.discounted_reset_return += reset_discount_weight_ * reset_task_reward(result);
  reset_discount_weight_ *= config_.reset_discount;
  loss.add(learn_from_step(*reset_, action, result));
  observation_.swap(next_observation_);
  if (result.terminated) record.terminated = true;
  return !result.terminated;
}

}  // namespace lnt
