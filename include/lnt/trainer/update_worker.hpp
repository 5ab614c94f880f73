// A worker thread that runs one agent's update while the calling thread runs
// the other's: the two agents of Leave No Trace learn at once on two cores.
// Hand-off by an atomic (C++20 wait/notify): no lock and no allocation per step.
#pragma once

#include <atomic>
#include <exception>
#include <thread>

#include "lnt/core/agent.hpp"

namespace lnt {

class UpdateWorker {
 public:
  UpdateWorker();
  ~UpdateWorker();
  UpdateWorker(const UpdateWorker&) = delete;
  UpdateWorker& operator=(const UpdateWorker&) = delete;

  // Start agent.update() on the worker thread; wait() must follow before the next start().
  void start(Agent& agent);
  // Wait for the update started last; returns its stats or rethrows its exception.
  UpdateStats wait();
  // Seconds the update started last took, after wait().
  double seconds() const { return seconds_; }

 private:
  void loop();

  enum State : int { idle, working, finished, stopping };
  std::atomic<int> state_{idle};
  Agent* agent_ = nullptr;
  UpdateStats result_;
  double seconds_ = 0.0;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace lnt
