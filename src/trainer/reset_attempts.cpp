// Reset attempt counting.
#include "lnt/trainer/reset_attempts.hpp"

#include <stdexcept>

namespace lnt {

ResetAttempts::ResetAttempts(int64_t budget) : budget_(budget) {
  if (budget < 1) throw std::invalid_argument("ResetAttempts: budget N must be >= 1");
}

bool ResetAttempts::record(bool reached_reset_set) {
  if (reached_reset_set) {
    failed_in_a_row_ = 0;
    return false;
  }
  if (++failed_in_a_row_ >= budget_) {
    failed_in_a_row_ = 0;
    return true;
  }
  return false;
}

}  // namespace lnt
