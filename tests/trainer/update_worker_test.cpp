// The update worker: an agent's update on another thread, its stats and its
// exceptions handed back to the caller.
#include "lnt/trainer/update_worker.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

#include "support/scripted.hpp"

namespace lnt {
namespace {

// Counts its updates, reports the thread it ran on, and throws on request.
class ThreadRecordingAgent : public testing::ScriptedAgent {
 public:
  ThreadRecordingAgent() : ScriptedAgent([](float) { return int64_t{0}; }) {}
  UpdateStats update() override {
    thread = std::this_thread::get_id();
    ++updates;
    if (fail) throw std::runtime_error("update " + std::to_string(updates) + " failed");
    return {true, static_cast<double>(updates)};
  }
  std::thread::id thread;
  bool fail = false;
};

TEST(UpdateWorker, RunsTheUpdateOnItsOwnThreadAndReturnsItsStats) {
  UpdateWorker worker;
  ThreadRecordingAgent agent;
  for (int i = 1; i <= 3; ++i) {
    worker.start(agent);
    const UpdateStats stats = worker.wait();
    EXPECT_TRUE(stats.updated);
    EXPECT_EQ(stats.loss, static_cast<double>(i));
  }
  EXPECT_EQ(agent.updates, 3);
  EXPECT_NE(agent.thread, std::this_thread::get_id());
}

TEST(UpdateWorker, RethrowsTheUpdatesExceptionAndGoesOn) {
  UpdateWorker worker;
  ThreadRecordingAgent agent;
  agent.fail = true;
  worker.start(agent);
  try {
    worker.wait();
    FAIL() << "the exception was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "update 1 failed");
  }
  agent.fail = false;
  worker.start(agent);
  EXPECT_EQ(worker.wait().loss, 2.0);
}

}  // namespace
}  // namespace lnt
