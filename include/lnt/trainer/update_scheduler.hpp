// Who updates when, after each env step of Algorithm 1: the agent in control,
// with shared experience the other agent too, then the failure estimator,
// whose target reads the forward policy. With parallel updates they run on two
// threads: both agents at once (the failure estimator after the forward agent,
// on the calling thread), or a lone agent with its critic members split across
// the two; whichever thread ends first helps the other.
#pragma once

#include <memory>

#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/failure_estimator.hpp"
#include "lnt/trainer/trainer_profile.hpp"
#include "lnt/trainer/update_worker.hpp"

namespace lnt {

class UpdateScheduler {
 public:
  // `reset` and `failure` may be null. The agents and the estimator must
  // outlive the scheduler; with `parallel`, they share work with its worker thread.
  UpdateScheduler(Agent& forward, Agent* reset, FailureEstimator* failure, bool parallel);
  ~UpdateScheduler();
  UpdateScheduler(const UpdateScheduler&) = delete;
  UpdateScheduler& operator=(const UpdateScheduler&) = delete;

  // Update `mine` and, when given, `other`; then, with `failure_too`, the
  // failure estimator. Returns the stats of mine.
  UpdateStats update(Agent& mine, Agent* other, bool failure_too = false);

  // Add the updates' timings to `profile` from now on (nullptr: stop).
  void profile(TrainerProfile* profile) { profile_ = profile; }

 private:
  // Give every agent that can share work (and the failure critic) `work`, or nullptr: none.
  void share(WorkShare* work);
  // agent.update() on the calling thread, timed.
  UpdateStats timed_update(Agent& agent);
  // The failure estimator's update, timed (on the thread that ran the forward agent's).
  void update_failure();
  // Both agents at once: the thread of the shorter share (as the last updates
  // went) first helps the longer one, then runs its own.
  UpdateStats update_both(Agent& mine, Agent& other, bool with_failure);
  // One update() of `agent` that took `seconds`: its running mean of update
  // times, and the attached profile.
  void note_update(const Agent& agent, const UpdateStats& stats, double seconds, bool on_main_thread);
  double typical_update_seconds(const Agent& agent) const;

  Agent& forward_;
  Agent* reset_;
  FailureEstimator* failure_;
  std::unique_ptr<UpdateWorker> worker_;  // Set with parallel updates.
  // The recent update times (forward, reset, failure estimator): who helps whom first.
  double update_seconds_[3] = {0.0, 0.0, 0.0};
  TrainerProfile* profile_ = nullptr;
};

}  // namespace lnt
