// The failure critic's part in an early abort: its heads' values Q_fail(s, a)
// veto a forward action above epsilon, as the abort rule votes, and after such
// an abort the reset phase may first steer away from the failure, taking the
// candidate action of lowest risk until the risk is below epsilon / 2.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/core/failure_estimator.hpp"
#include "lnt/trainer/trainer_config.hpp"
#include "lnt/trainer/trainer_profile.hpp"

namespace lnt {

class FailureVeto {
 public:
  // `estimator` must outlive the veto.
  FailureVeto(const FailureAbortConfig& config, FailureEstimator& estimator, const Space& actions);

  // Whether Q_fail of `action` at `observation` fails the abort rule. Never in
  // the reset set (an abort there has nothing to undo) nor before abort_starts env steps.
  bool vetoes(std::span<const float> observation, const Action& action, bool at_reset_state, int64_t env_steps);
  // Give the estimator one env step of either agent.
  void observe(std::span<const float> observation, const Action& action, const StepResult& result,
               std::span<const float> next_observation);

  // Whether an abort by the failure critic is followed by steering steps (stabilise_steps > 0).
  bool steers() const { return !candidates_.empty(); }
  // Whether the next reset step still steers, after `steps_taken` steering
  // steps: while fewer than stabilise_steps and the least risky candidate's
  // risk is at least epsilon / 2. That candidate is then steering_action().
  // Candidates on a box space: both agents' best actions and uniform draws from `rng`.
  bool keep_steering(std::span<const float> observation, int64_t steps_taken, Agent& forward, Agent& reset,
                     std::mt19937_64& rng);
  const Action& steering_action() const { return steering_action_; }

  // Add the act, query and observe timings to `profile` from now on (nullptr: stop).
  void profile(TrainerProfile* profile) { profile_ = profile; }

 private:
  // Into steering_action_: the candidate of lowest failure risk; returns that risk.
  double least_risky_action(std::span<const float> observation, Agent& forward, Agent& reset, std::mt19937_64& rng);

  FailureAbortConfig config_;
  FailureEstimator& estimator_;
  const Space& actions_;
  std::vector<float> values_;
  std::vector<Action> candidates_;  // Allocated once when steering is on.
  Action steering_action_;
  TrainerProfile* profile_ = nullptr;
};

}  // namespace lnt
