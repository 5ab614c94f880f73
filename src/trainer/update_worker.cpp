// The update worker thread and the sharing of ranges between it and the
// calling thread.
#include "lnt/trainer/update_worker.hpp"

#include "lnt/core/clock.hpp"

namespace lnt {

UpdateWorker::UpdateWorker() : thread_([this] { loop(); }) {}

UpdateWorker::~UpdateWorker() {
  state_.store(stopping, std::memory_order_release);
  signal();
  thread_.join();
}

void UpdateWorker::signal() {
  events_.fetch_add(1, std::memory_order_acq_rel);
  events_.notify_all();
}

int UpdateWorker::slot_of_this_thread() const { return std::this_thread::get_id() == thread_.get_id() ? 1 : 0; }

void UpdateWorker::start(Agent& agent, double help_first) {
  agent_ = &agent;
  help_first_ = help_first;
  error_ = nullptr;
  state_.store(working, std::memory_order_release);
  signal();
}

void UpdateWorker::begin_assisting() {
  state_.store(assisting, std::memory_order_release);
  signal();
}

void UpdateWorker::end_assisting() {
  // every range the worker took has returned: the calling thread's for_ranges() waited for them
  state_.store(idle, std::memory_order_release);
  signal();
}

void UpdateWorker::help_for(double seconds) {
  if (seconds <= 0.0) return;
  const auto begin = Clock::now();
  help(
      0, [&] { return state_.load(std::memory_order_acquire) == finished || seconds_since(begin) >= seconds; },
      /*timed=*/true);
}

UpdateStats UpdateWorker::wait() {
  help(
      0, [this] { return state_.load(std::memory_order_acquire) == finished; }, /*timed=*/false);
  state_.store(idle, std::memory_order_release);
  signal();
  if (error_) std::rethrow_exception(error_);
  return result_;
}

std::optional<RangeTask> UpdateWorker::claim(Job& job, int64_t& first, int64_t& count) {
  std::lock_guard<std::mutex> lock(job.mutex);
  if (!job.task || job.next >= job.size) return std::nullopt;
  first = job.next;
  count = 1;
  ++job.next;
  return job.task;
}

void UpdateWorker::run(Job& job, RangeTask task, int64_t first, int64_t count, double* seconds) {
  const auto begin = seconds ? Clock::now() : Clock::time_point{};
  try {
    task(first, count);
  } catch (...) {
    std::lock_guard<std::mutex> lock(job.mutex);
    if (!job.error) job.error = std::current_exception();
  }
  if (seconds) *seconds += seconds_since(begin);  // before the release below: the job's owner may read it then
  job.done.fetch_add(count, std::memory_order_acq_rel);
  signal();
}

template <class Stop>
void UpdateWorker::help(int me, Stop stop, bool timed) {
  Job& other = jobs_[1 - me];
  helping_[me].store(true, std::memory_order_release);
  struct Helping {
    std::atomic<bool>& flag;
    ~Helping() { flag.store(false, std::memory_order_release); }
  } helping{helping_[me]};
  for (;;) {
    const uint32_t seen = events_.load(std::memory_order_acquire);
    if (stop()) return;
    int64_t first = 0, count = 0;
    if (const auto task = claim(other, first, count)) {
      run(other, *task, first, count, &times_[me].helping);
      continue;
    }
    if (timed)
      std::this_thread::yield();  // no event marks the end of the time: look again
    else
      events_.wait(seen, std::memory_order_acquire);
  }
}

void UpdateWorker::for_ranges(int64_t n, RangeTask task) {
  if (n <= 0) return;
  const int me = slot_of_this_thread();
  Job& job = jobs_[me];
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    job.task = task;
    job.size = n;
    job.next = 0;
    job.error = nullptr;
    job.done.store(0, std::memory_order_release);
  }
  signal();
  // one piece at a time, so that the other thread, once it is free, takes what is left: on the
  // cheetah (lnt bench --loop) this beat taking the whole range while the other thread was busy and
  // halves while it helped, 2.0-3.4% more steps/s at batch 256 and 0.5-2.7% at 64 (docs/performance.md)
  int64_t first = 0, count = 0;
  for (;;) {
    if (!claim(job, first, count)) break;
    run(job, task, first, count);
  }
  if (job.done.load(std::memory_order_acquire) < n) {  // the other thread still runs a range of this job
    const auto begin = Clock::now();
    for (;;) {
      const uint32_t seen = events_.load(std::memory_order_acquire);
      if (job.done.load(std::memory_order_acquire) >= n) break;
      events_.wait(seen, std::memory_order_acquire);
    }
    times_[me].waiting += seconds_since(begin);
  }
  std::exception_ptr error;
  {
    std::lock_guard<std::mutex> lock(job.mutex);
    job.task.reset();
    job.size = job.next = 0;
    error = job.error;
    job.error = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

void UpdateWorker::loop() {
  for (;;) {
    const uint32_t seen = events_.load(std::memory_order_acquire);
    const int s = state_.load(std::memory_order_acquire);
    if (s == stopping) return;
    if (s == assisting) {
      help(
          1, [this] { return state_.load(std::memory_order_acquire) != assisting; }, /*timed=*/false);
      continue;
    }
    if (s != working) {
      events_.wait(seen, std::memory_order_acquire);
      continue;
    }
    if (help_first_ > 0.0) {
      const auto begin = Clock::now();
      help(
          1, [&] { return seconds_since(begin) >= help_first_; }, /*timed=*/true);
    }
    const auto begin = Clock::now();
    try {
      result_ = agent_->update();
    } catch (...) {
      error_ = std::current_exception();
    }
    seconds_ = seconds_since(begin);
    state_.store(finished, std::memory_order_release);
    signal();
    // help the calling thread's update until it has collected this one
    help(
        1, [this] { return state_.load(std::memory_order_acquire) != finished; }, /*timed=*/false);
  }
}

}  // namespace lnt
