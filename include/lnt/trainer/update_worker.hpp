// A worker thread that runs one agent's update while the calling thread runs
// the other's: the two agents of Leave No Trace learn at once on two cores.
// Whichever thread finishes first helps the other with the work its agent
// shares (WorkShare): the members of a critic ensemble, the pieces of an Adam
// step, taken one at a time by each thread; a thread may also help for a while
// before it starts its own update. With one
// agent to update, the worker only helps: the calling thread runs the update
// and the worker takes pieces of each range it shares.
// Hand-offs by atomics (C++20 wait/notify); no allocation per step.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "lnt/core/agent.hpp"
#include "lnt/core/work_share.hpp"

namespace lnt {

class UpdateWorker final : public WorkShare {
 public:
  UpdateWorker();
  ~UpdateWorker() override;
  UpdateWorker(const UpdateWorker&) = delete;
  UpdateWorker& operator=(const UpdateWorker&) = delete;

  // Start agent.update() on the worker thread, after it has first helped the
  // calling thread for up to `help_first` seconds; wait() must follow before the next start().
  void start(Agent& agent, double help_first = 0.0);
  // On the calling thread, after start(): help the worker's update for up to `seconds`
  // (less if it ends), before the caller runs an update of its own.
  void help_for(double seconds);
  // Wait for the update started last, helping with the work it shares;
  // returns its stats or rethrows its exception.
  UpdateStats wait();
  // On the calling thread, with no update started: run work() (a lone agent's update, say)
  // while the worker takes ranges of what it shares.
  template <class Work>
  void assisted(Work&& work) {
    begin_assisting();
    struct End {
      UpdateWorker* worker;
      ~End() { worker->end_assisting(); }
    } end{this};
    work();
  }
  // Seconds the update started last took, after wait().
  double seconds() const { return seconds_; }

  // What a thread did besides its own work, in seconds since construction; read a thread's
  // after wait(). Slot 0: the thread that calls start(), slot 1: the worker.
  struct ThreadTimes {
    double helping = 0.0;  // Running ranges of the other thread's job.
    double waiting = 0.0;  // In for_ranges(), waiting for ranges the other thread runs.
  };
  const ThreadTimes& times(int slot) const { return times_[slot]; }
  // Whether a thread waits to take ranges of the other's job (before or after its own update).
  bool helping(int slot) const { return helping_[slot].load(std::memory_order_acquire); }

  // Called from the worker thread or the thread that calls start(): the other
  // one takes ranges once it has finished its own update.
  void for_ranges(int64_t n, RangeTask task) override;

 private:
  // The ranges one thread has put up for sharing.
  struct Job {
    std::mutex mutex;               // Guards task, size and next.
    std::optional<RangeTask> task;  // Set while the job is up.
    int64_t size = 0, next = 0;     // [next, size) is not taken yet.
    std::atomic<int64_t> done{0};   // Pieces whose range has returned.
    std::exception_ptr error;       // The first exception of a range (under mutex).
  };
  enum State : int { idle, working, finished, assisting, stopping };

  void begin_assisting();
  void end_assisting();
  void loop();
  int slot_of_this_thread() const;
  // Take the next piece of `job` (a range of one); nothing when nothing is left.
  static std::optional<RangeTask> claim(Job& job, int64_t& first, int64_t& count);
  void run(Job& job, RangeTask task, int64_t first, int64_t count, double* seconds = nullptr);
  // Run ranges of the other thread's job until stop() holds; `timed`: stop() turns true by
  // the clock alone, with no event to wake on, so look again instead of sleeping.
  template <class Stop>
  void help(int me, Stop stop, bool timed);
  void signal();

  std::atomic<uint32_t> events_{0};  // Bumped at every change the threads wait on.
  std::atomic<int> state_{idle};
  std::atomic<bool> helping_[2]{};  // Whether a thread is in help(), ready to take ranges.
  Job jobs_[2];                     // [0]: the calling thread's, [1]: the worker's.
  ThreadTimes times_[2];
  Agent* agent_ = nullptr;
  double help_first_ = 0.0;
  UpdateStats result_;
  double seconds_ = 0.0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace lnt
