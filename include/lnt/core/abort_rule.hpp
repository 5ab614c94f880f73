// Early-abort rules over an ensemble of K reset-critic values, and over the
// K failure probabilities of the failure critic.
#pragma once

#include <span>
#include <string>

#include "lnt/core/fields.hpp"

namespace lnt {

// How K reset-critic values Q_k(s, a) are combined to decide an early abort.
enum class AbortRule {
  optimistic,   // Abort only if all K values are below Q_min.
  realistic,    // Abort if the mean of the K values is below Q_min.
  pessimistic,  // Abort if any of the K values is below Q_min.
};

// True when the proposed action must be vetoed. Comparisons are strict:
// a value exactly at Q_min is safe.
bool should_abort(AbortRule rule, std::span<const float> q_values, double q_min);

// The same vote over K failure probabilities Q_fail,k(s, a): true when it says
// they are above epsilon (optimistic: all of them, realistic: their mean,
// pessimistic: any). Comparisons are strict: a value exactly at epsilon is safe.
bool should_abort_on_failure(AbortRule rule, std::span<const float> failure_values, double epsilon);

// The one number that vote compares with epsilon: the smallest of the K
// values (optimistic), their mean (realistic) or the largest (pessimistic).
// should_abort_on_failure(rule, p, epsilon) == (failure_risk(rule, p) > epsilon).
double failure_risk(AbortRule rule, std::span<const float> failure_values);

inline const Choices<AbortRule> kAbortRules{{"optimistic", AbortRule::optimistic},
                                            {"realistic", AbortRule::realistic},
                                            {"pessimistic", AbortRule::pessimistic}};
// The config name of a rule ("optimistic", "realistic", "pessimistic").
inline std::string to_string(AbortRule rule) { return name_of(kAbortRules, rule); }

}  // namespace lnt
