// The failure estimator interface the trainer holds beside the two agents: it
// learns from every env step the discounted probability Q_fail(s, a) that the
// forward policy fails after a (the failure critic is lnt's one), and its
// values can veto a forward action ([failure] of the config).
#pragma once

#include <cstdint>
#include <span>

#include "lnt/core/agent.hpp"
#include "lnt/core/space.hpp"
#include "lnt/core/work_share.hpp"

namespace lnt {

class FailureEstimator {
 public:
  virtual ~FailureEstimator() = default;

  // Store one env step of either agent: its observable cost in [0, 1]
  // (StepResult::cost) and whether s' is terminal.
  virtual void observe(std::span<const float> observation, const Action& action, double cost,
                       std::span<const float> next_observation, bool terminal) = 0;
  // Take the learning step due after the latest observe(), with the forward
  // agent's best actions (Agent::act_batch) at the next states.
  virtual UpdateStats update(Agent& forward_agent) = 0;
  // Number K of failure heads whose values values() writes.
  virtual int64_t ensemble_size() const = 0;
  // Write the K failure probabilities Q_fail,k(observation, action), in [0, 1], into `out`.
  virtual void values(std::span<const float> observation, const Action& action, std::span<float> out) = 0;
  // Where update() may hand independent pieces (its K heads) to another thread; nullptr: none.
  virtual void share_work(WorkShare* work) { (void)work; }
  // Floating-point operations of one learning step (for lnt bench); 0: not known.
  virtual double update_flops() const { return 0.0; }
};

}  // namespace lnt
