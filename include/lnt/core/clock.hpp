// Timing work: the one steady clock lnt measures with, and the seconds since
// a point of it.
#pragma once

#include <chrono>

namespace lnt {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace lnt
