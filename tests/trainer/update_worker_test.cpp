// The update worker: an agent's update on another thread, its stats and its
// exceptions handed back to the caller.
#include "lnt/trainer/update_worker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "support/scripted.hpp"

namespace lnt {
namespace {

// Counts its updates, reports the thread it ran on, and throws on request.
class ThreadRecordingAgent : public testing::ScriptedAgent {
 public:
  ThreadRecordingAgent() : ScriptedAgent([](float) { return int64_t{0}; }) {}
  UpdateStats update() override {
    thread = std::this_thread::get_id();
    std::this_thread::sleep_for(sleep);
    ++updates;
    if (fail) throw std::runtime_error("update " + std::to_string(updates) + " failed");
    return {true, static_cast<double>(updates)};
  }
  std::thread::id thread;
  bool fail = false;
  std::chrono::milliseconds sleep{0};  // How long an update takes.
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

// The calling thread's update shares n pieces; the worker, its own update done, takes some.
class SharingAgent : public testing::ScriptedAgent {
 public:
  SharingAgent(UpdateWorker& work, int64_t n) : ScriptedAgent([](float) { return int64_t{0}; }), work_(work), n_(n) {}
  UpdateStats update() override {
    const auto owner = std::this_thread::get_id();
    taken.assign(static_cast<size_t>(n_), 0);
    threads.assign(static_cast<size_t>(n_), std::thread::id());
    auto piece = [&](int64_t first, int64_t count) {
      for (int64_t i = first; i < first + count; ++i) {
        ++taken[i];
        threads[i] = std::this_thread::get_id();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        if (fail_elsewhere && std::this_thread::get_id() != owner)
          throw std::runtime_error("piece " + std::to_string(i) + " failed");
      }
    };
    work_.for_ranges(n_, piece);
    return {true, 0.0};
  }
  // How many pieces ran on the thread `id`.
  int pieces_on(std::thread::id id) const { return static_cast<int>(std::count(threads.begin(), threads.end(), id)); }
  std::vector<int> taken;
  std::vector<std::thread::id> threads;
  bool fail_elsewhere = false;  // Pieces throw on the other thread.

 private:
  UpdateWorker& work_;
  int64_t n_;
};

TEST(UpdateWorker, SharesRangesEachPieceOnceAndTheIdleThreadHelps) {
  UpdateWorker worker;
  SharingAgent sharing(worker, 16);
  ThreadRecordingAgent quick;
  worker.start(quick);
  while (!worker.helping(1)) std::this_thread::yield();  // the worker helps from the first piece on
  sharing.update();
  worker.wait();
  EXPECT_EQ(sharing.taken, std::vector<int>(16, 1));
  const int on_worker = sharing.pieces_on(quick.thread);
  EXPECT_GT(on_worker, 0) << "the worker, idle, took no piece";
  EXPECT_LT(on_worker, 16) << "the calling thread took no piece";
  EXPECT_GT(worker.times(1).helping, 0.0);
}

TEST(UpdateWorker, ARangeThatThrowsOnTheOtherThreadIsRethrownToItsOwner) {
  UpdateWorker worker;
  SharingAgent sharing(worker, 16);
  ThreadRecordingAgent quick;
  sharing.fail_elsewhere = true;
  worker.start(quick);
  while (!worker.helping(1)) std::this_thread::yield();
  EXPECT_THROW(sharing.update(), std::runtime_error);
  worker.wait();
  // without a thread to help, the owner runs every piece itself
  sharing.fail_elsewhere = false;
  sharing.update();
  EXPECT_EQ(sharing.taken, std::vector<int>(16, 1));
  for (const auto& id : sharing.threads) EXPECT_EQ(id, std::this_thread::get_id());
}

// One agent alone: its update runs on the calling thread and the worker, only helping, takes
// pieces of what it shares; afterwards the worker runs updates as before.
TEST(UpdateWorker, ALoneUpdateIsAssistedByTheWorker) {
  UpdateWorker worker;
  SharingAgent sharing(worker, 16);
  worker.assisted([&] {
    while (!worker.helping(1)) std::this_thread::yield();  // the worker helps from the first piece on
    sharing.update();
  });
  EXPECT_EQ(sharing.taken, std::vector<int>(16, 1));
  const int on_caller = sharing.pieces_on(std::this_thread::get_id());
  EXPECT_GT(on_caller, 0) << "the calling thread took no piece";
  EXPECT_LT(on_caller, 16) << "the worker took no piece";
  EXPECT_FALSE(worker.helping(0));
  ThreadRecordingAgent agent;
  worker.start(agent);
  EXPECT_TRUE(worker.wait().updated);
  EXPECT_NE(agent.thread, std::this_thread::get_id());
}

// Pieces go one at a time: the worker, busy with its own update when they are put up, still
// takes some once it is done.
TEST(UpdateWorker, PiecesGoOneAtATimeSoALateHelperTakesSome) {
  UpdateWorker worker;
  SharingAgent sharing(worker, 16);
  ThreadRecordingAgent slow;
  slow.sleep = std::chrono::milliseconds(6);
  worker.start(slow);
  sharing.update();  // 16 pieces of 2 ms each
  worker.wait();
  EXPECT_EQ(sharing.taken, std::vector<int>(16, 1));
  const int on_worker = sharing.pieces_on(slow.thread);
  EXPECT_GT(on_worker, 0) << "the worker, done with its update, took no piece";
  EXPECT_LT(on_worker, 16) << "the calling thread took no piece";
}

// A head start of helping ends by the clock even when no work comes to take.
TEST(UpdateWorker, HeadStartsEndByTheClockWithNothingToTake) {
  UpdateWorker worker;
  ThreadRecordingAgent quick;
  const auto begin = std::chrono::steady_clock::now();
  worker.start(quick, /*help_first=*/0.02);  // the caller shares nothing
  worker.wait();
  EXPECT_EQ(quick.updates, 1);
  worker.start(quick);
  worker.help_for(0.02);  // ends early: the worker's update is done
  worker.wait();
  EXPECT_EQ(quick.updates, 2);
  EXPECT_GE(std::chrono::steady_clock::now() - begin, std::chrono::milliseconds(20));
}

}  // namespace
}  // namespace lnt
