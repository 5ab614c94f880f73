// Work an agent may share with another thread during its update: a range of
// independent pieces (the members of a critic ensemble, say), cut into
// disjoint sub-ranges that may run on different threads. An agent's numbers
// must not depend on the cut, so one thread or two give the same result.
#pragma once

#include <cstdint>
#include <type_traits>

namespace lnt {

// A non-owning reference to a callable `void(int64_t first, int64_t count)`:
// no allocation, valid while the callable lives.
class RangeTask {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::remove_cvref_t<F>, RangeTask>>>
  RangeTask(F&& f)  // NOLINT: implicit on purpose, like std::function
      : object_(const_cast<void*>(static_cast<const void*>(&f))), call_([](void* o, int64_t first, int64_t count) {
          (*static_cast<std::remove_reference_t<F>*>(o))(first, count);
        }) {}
  void operator()(int64_t first, int64_t count) const { call_(object_, first, count); }

 private:
  void* object_;
  void (*call_)(void*, int64_t, int64_t);
};

class WorkShare {
 public:
  virtual ~WorkShare() = default;
  // Call task(first, count) over disjoint ranges that cover [0, n), on this
  // thread and perhaps on another; returns when all have returned, rethrowing
  // the first exception one of them threw.
  virtual void for_ranges(int64_t n, RangeTask task) = 0;
};

// task over [0, n): shared through `work` when there is one, else as one range on this thread.
inline void for_ranges(WorkShare* work, int64_t n, RangeTask task) {
  if (work)
    work->for_ranges(n, task);
  else if (n > 0)
    task(0, n);
}

}  // namespace lnt
