// The trainer's environment step, timed and guarded: an environment's exception
// and a value it returns that is not finite become an EnvironmentError that
// names the env step and the phase (or, as run.non_finite says, a simulation failure);
// then the step's listener hears of it.
#include <exception>
#include <string>

#include "lnt/core/error.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

std::string Trainer::step_context() const {
  return "env step " + std::to_string(counters_.env_steps + 1) + " (" + phase_ + " phase of episode " +
         std::to_string(counters_.episodes) + ")";
}

StepResult Trainer::step_environment(const Action& action) {
  StepResult result;
  {
    if (clock_) clock_->before_step();  // the real-time loop: the step waits for its tick
    Stopwatch time(timing(&TrainerProfile::env));
    try {
      result = env_.step(action, next_observation_);
    } catch (const std::exception& e) {  // the environment's own exception goes on nested in it
      std::throw_with_nested(EnvironmentError(step_context() + ": step() threw: " + e.what()));
    }
    if (clock_) clock_->after_step();
  }
  if (!result.failure) {
    if (const std::optional<NonFiniteValue> bad = non_finite_value(result, next_observation_)) {
      if (config_.non_finite != NonFinitePolicy::simulation_failure)
        throw EnvironmentError(step_context() + ": step() returned " + bad->describe() +
                               " (run.non_finite = \"simulation_failure\" counts such steps and goes on)");
      result.failure = bad->failure();
    }
  }
  if (on_step_)  // outside the env's timing: a listener's time is not the environment's
    on_step_(StepEvent{counters_.env_steps + 1, counters_.episodes, phase_, observation_, next_observation_, &action,
                       &result});
  return result;
}

}  // namespace lnt
