// The failure critic's veto and the steering steps after it (failure_veto.hpp).
#include "lnt/trainer/failure_veto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lnt {

FailureVeto::FailureVeto(const FailureAbortConfig& config, FailureEstimator& estimator, const Space& actions)
    : config_(config), estimator_(estimator), actions_(actions) {
  values_.assign(static_cast<size_t>(estimator_.ensemble_size()), 0.0f);
  if (config_.stabilise_steps <= 0) return;
  const int64_t n = actions.is_discrete() ? actions.n : std::max<int64_t>(config_.stabilise_candidates, 1);
  candidates_.assign(static_cast<size_t>(n), Action::for_space(actions));
  steering_action_ = Action::for_space(actions);
}

bool FailureVeto::vetoes(std::span<const float> observation, const Action& action, bool at_reset_state,
                         int64_t env_steps) {
  // in the reset set an abort has nothing to undo: the reset phase would end at once, and the next episode
  // would be vetoed again, with nothing learnt in between
  if (at_reset_state || env_steps < config_.abort_starts) return false;
  {
    Stopwatch time(profile_slot(profile_, &TrainerProfile::query));
    estimator_.values(observation, action, values_);
  }
  return should_abort_on_failure(config_.abort_rule, values_, config_.epsilon);
}

void FailureVeto::observe(std::span<const float> observation, const Action& action, const StepResult& result,
                          std::span<const float> next_observation) {
  const auto start = profile_ ? Clock::now() : Clock::time_point{};
  estimator_.observe(observation, action, result.cost, next_observation, result.terminated);
  if (profile_) add_failure_seconds(*profile_, seconds_since(start));
}

bool FailureVeto::keep_steering(std::span<const float> observation, int64_t steps_taken, Agent& forward, Agent& reset,
                                std::mt19937_64& rng) {
  return steps_taken < config_.stabilise_steps &&
         least_risky_action(observation, forward, reset, rng) >= 0.5 * config_.epsilon;
}

double FailureVeto::least_risky_action(std::span<const float> observation, Agent& forward, Agent& reset,
                                       std::mt19937_64& rng) {
  if (actions_.is_discrete()) {
    for (size_t i = 0; i < candidates_.size(); ++i) candidates_[i].index = static_cast<int64_t>(i);
  } else {
    {
      Stopwatch time(profile_slot(profile_, &TrainerProfile::act));
      forward.act(observation, /*explore=*/false, candidates_[0]);
      if (candidates_.size() > 1) reset.act(observation, /*explore=*/false, candidates_[1]);
    }
    for (size_t i = 2; i < candidates_.size(); ++i)
      for (size_t d = 0; d < candidates_[i].values.size(); ++d) {
        const double low = actions_.low[d], high = actions_.high[d];
        const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        candidates_[i].values[d] =
            static_cast<float>(std::isfinite(high - low) ? low + u * (high - low) : 2.0 * u - 1.0);
      }
  }
  double least = std::numeric_limits<double>::infinity();
  for (const Action& candidate : candidates_) {
    {
      Stopwatch time(profile_slot(profile_, &TrainerProfile::query));
      estimator_.values(observation, candidate, values_);
    }
    const double risk = failure_risk(config_.abort_rule, values_);
    if (risk < least) {  // the first of equal risks: the forward agent's own action on a box space
      least = risk;
      steering_action_.index = candidate.index;
      steering_action_.values = candidate.values;
    }
  }
  return least;
}

}  // namespace lnt
