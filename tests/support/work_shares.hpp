// Work shares for tests: every range cut into single members on this thread,
// or the odd members on a thread of their own at the same time.
#pragma once

#include <cstdint>
#include <exception>
#include <thread>

#include "lnt/core/work_share.hpp"

namespace lnt::testing {

// Cuts every range into single members and runs them last first, on this thread.
class MemberByMember : public WorkShare {
 public:
  void for_ranges(int64_t n, RangeTask task) override {
    for (int64_t m = n - 1; m >= 0; --m) task(m, 1);
  }
};

// Runs the odd members on a thread of their own while this thread runs the even ones, at once.
class OddMembersElsewhere : public WorkShare {
 public:
  void for_ranges(int64_t n, RangeTask task) override {
    std::exception_ptr error;
    std::thread other([&] {
      try {
        for (int64_t m = 1; m < n; m += 2) task(m, 1);
      } catch (...) {
        error = std::current_exception();
      }
    });
    std::exception_ptr mine;
    try {
      for (int64_t m = 0; m < n; m += 2) task(m, 1);
    } catch (...) {
      mine = std::current_exception();
    }
    other.join();
    if (mine) std::rethrow_exception(mine);
    if (error) std::rethrow_exception(error);
  }
};

}  // namespace lnt::testing
