// The update worker thread.
#include "lnt/trainer/update_worker.hpp"

#include <chrono>

#include <torch/torch.h>

namespace lnt {

UpdateWorker::UpdateWorker() : thread_([this] { loop(); }) {}

UpdateWorker::~UpdateWorker() {
  state_.store(stopping, std::memory_order_release);
  state_.notify_one();
  thread_.join();
}

void UpdateWorker::start(Agent& agent) {
  agent_ = &agent;
  error_ = nullptr;
  state_.store(working, std::memory_order_release);
  state_.notify_one();
}

UpdateStats UpdateWorker::wait() {
  state_.wait(working, std::memory_order_acquire);
  state_.store(idle, std::memory_order_relaxed);
  if (error_) std::rethrow_exception(error_);
  return result_;
}

void UpdateWorker::loop() {
  for (;;) {
    state_.wait(idle, std::memory_order_acquire);
    const int s = state_.load(std::memory_order_acquire);
    if (s == stopping) return;
    if (s != working) continue;
    const auto begin = std::chrono::steady_clock::now();
    try {
      result_ = agent_->update();
    } catch (...) {
      error_ = std::current_exception();
    }
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    state_.store(finished, std::memory_order_release);
    state_.notify_one();
  }
}

}  // namespace lnt
