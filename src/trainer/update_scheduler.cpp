// The updates after each env step, on one thread or two (update_scheduler.hpp).
#include "lnt/trainer/update_scheduler.hpp"

#include <cmath>

namespace lnt {

namespace {

// A running mean of the recent update times, from which the threads decide who helps whom first.
void track_update_seconds(double& typical, double seconds) {
  typical = typical == 0.0 ? seconds : 0.9 * typical + 0.1 * seconds;
}

}  // namespace

UpdateScheduler::UpdateScheduler(Agent& forward, Agent* reset, FailureEstimator* failure, bool parallel)
    : forward_(forward), reset_(reset), failure_(failure) {
  if (!parallel) return;
  worker_ = std::make_unique<UpdateWorker>();
  share(worker_.get());
}

void UpdateScheduler::share(WorkShare* work) {
  // whichever update ends first helps the other (agents with the WorkSharing facet)
  if (WorkSharing* f = facet<WorkSharing>(forward_)) f->share_work(work);
  if (WorkSharing* r = reset_ ? facet<WorkSharing>(*reset_) : nullptr) r->share_work(work);
  if (failure_) failure_->share_work(work);  // its heads too, after the forward agent's update
}

UpdateScheduler::~UpdateScheduler() {
  if (worker_) share(nullptr);
}

UpdateStats UpdateScheduler::timed_update(Agent& agent) {
  const auto start = Clock::now();
  const UpdateStats stats = agent.update();
  note_update(agent, stats, seconds_since(start), true);
  return stats;
}

void UpdateScheduler::update_failure() {
  const auto start = Clock::now();
  const UpdateStats stats = failure_->update(forward_);
  const double seconds = seconds_since(start);
  if (stats.updated) track_update_seconds(update_seconds_[2], seconds);
  if (profile_) {
    add_failure_seconds(*profile_, seconds);
    profile_->failure_updates += stats.updated;
  }
}

void UpdateScheduler::note_update(const Agent& agent, const UpdateStats& stats, double seconds, bool on_main_thread) {
  const bool forward = &agent == &forward_;
  if (stats.updated) track_update_seconds(update_seconds_[forward ? 0 : 1], seconds);
  if (!profile_) return;
  (forward ? profile_->forward_update : profile_->reset_update) += seconds;
  (forward ? profile_->forward_updates : profile_->reset_updates) += stats.updated;
  if (on_main_thread) profile_->main_update += seconds;
}

double UpdateScheduler::typical_update_seconds(const Agent& agent) const {
  return update_seconds_[&agent == &forward_ ? 0 : 1];
}

UpdateStats UpdateScheduler::update(Agent& mine, Agent* other, bool failure_too) {
  const bool with_failure = failure_too && failure_;
  if (!worker_) {
    const UpdateStats stats = timed_update(mine);
    if (other) timed_update(*other);
    if (with_failure) update_failure();
    return stats;
  }
  if (other) return update_both(mine, *other, with_failure);
  // one agent: the worker takes pieces of what it shares (critic members, Adam's pieces)
  const double helping_before = worker_->times(1).helping;
  UpdateStats stats;
  worker_->assisted([&] {
    stats = timed_update(mine);
    if (with_failure) update_failure();
  });
  if (profile_) profile_->worker_busy += worker_->times(1).helping - helping_before;
  return stats;
}

UpdateStats UpdateScheduler::update_both(Agent& mine, Agent& other, bool with_failure) {
  const UpdateWorker::ThreadTimes main_before = worker_->times(0), worker_before = worker_->times(1);
  // the failure estimator's target reads the forward policy: it updates after the forward agent, on the
  // calling thread, and the worker takes the reset agent; without it, the worker takes `other`
  Agent& here = with_failure ? forward_ : mine;
  Agent& there = &here == &mine ? other : mine;
  // the thread of the shorter share (as the last updates went) first helps the longer one for half
  // the difference, then runs its own; whichever ends first then helps the other to its end
  const double here_takes = typical_update_seconds(here) + (with_failure ? update_seconds_[2] : 0.0);
  const double there_takes = typical_update_seconds(there);
  const double head_start = 0.5 * std::abs(here_takes - there_takes);
  worker_->start(there, there_takes < here_takes ? head_start : 0.0);
  UpdateStats here_stats;
  try {
    if (here_takes < there_takes) {
      Stopwatch time(profile_slot(profile_, &TrainerProfile::idle));
      worker_->help_for(head_start);
    }
    here_stats = timed_update(here);
    if (with_failure) update_failure();
  } catch (...) {
    worker_->wait();  // never leave the worker running on an agent
    throw;
  }
  UpdateStats there_stats;
  {
    Stopwatch time(profile_slot(profile_, &TrainerProfile::idle));
    there_stats = worker_->wait();
  }
  note_update(there, there_stats, worker_->seconds(), false);
  if (profile_) {
    const UpdateWorker::ThreadTimes& main = worker_->times(0);
    const UpdateWorker::ThreadTimes& worker = worker_->times(1);
    profile_->main_waiting += main.waiting - main_before.waiting;
    profile_->helping += main.helping - main_before.helping;
    profile_->worker_busy +=
        worker_->seconds() - (worker.waiting - worker_before.waiting) + (worker.helping - worker_before.helping);
  }
  return &here == &mine ? here_stats : there_stats;
}

}  // namespace lnt
