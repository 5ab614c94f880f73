// Counting reset attempts: a hard reset is due when none of the last N reset
// phases ended in the reset set.
#pragma once

#include <cstdint>

namespace lnt {

// Tracks consecutive failed reset phases against the budget N.
class ResetAttempts {
 public:
  // `budget` is N >= 1, the number of reset attempts before a hard reset.
  explicit ResetAttempts(int64_t budget);

  // Record the end of one reset phase; returns true when a hard reset is due
  // (the last N phases all failed). A due hard reset clears the count.
  bool record(bool reached_reset_set);
  // Forget failed attempts (after a hard reset made for another reason).
  void clear() { failed_in_a_row_ = 0; }
  // Failed reset phases since the last success or hard reset.
  int64_t failed_in_a_row() const { return failed_in_a_row_; }
  // Restore the count (checkpoints).
  void set_failed_in_a_row(int64_t n) { failed_in_a_row_ = n; }

 private:
  int64_t budget_;
  int64_t failed_in_a_row_ = 0;
};

}  // namespace lnt
