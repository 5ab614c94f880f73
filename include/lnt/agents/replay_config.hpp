// What every replay-based learner here shares: the discount, the replay
// buffer, its minibatches and the K critics that draw from it.
#pragma once

#include <cstdint>
#include <string>

#include "lnt/core/fields.hpp"

namespace lnt {

// How the K ensemble members get their minibatches.
enum class EnsembleBatches {
  independent,  // Each member samples its own batch: online bootstrap, diverse members.
  shared,       // One batch for all: members differ by their initialisation only.
};

inline const Choices<EnsembleBatches> kEnsembleBatches{{"independent", EnsembleBatches::independent},
                                                       {"shared", EnsembleBatches::shared}};
inline std::string to_string(EnsembleBatches batches) { return name_of(kEnsembleBatches, batches); }

// Replay and ensemble settings (defaults: those of the off-policy actor-critics).
struct ReplayConfig {
  double gamma = 0.99;
  int64_t batch_size = 256;
  int64_t buffer_size = 1000000;
  int64_t learning_starts = 5000;
  int64_t train_every = 1;
  int64_t ensemble_size = 2;
  int64_t target_critics = 2;
  EnsembleBatches ensemble_batches = EnsembleBatches::shared;

  void fields(FieldVisitor& v) {
    v.number("gamma", gamma, {0.0, 1.0, false, true}, "Discount factor.");
    v.integer("batch_size", batch_size, {1, 1 << 20}, "Transitions per critic per update.");
    v.integer("buffer_size", buffer_size, {1, int64_t{1} << 32}, "Replay capacity in transitions.");
    v.integer("learning_starts", learning_starts, {0},
              "Transitions stored (actor-critics: acting at random) before the first update.");
    v.integer("train_every", train_every, {1}, "Stored transitions between updates.");
    v.integer("ensemble_size", ensemble_size, {1, 64}, "K, the number of critics (one batched network).");
    v.choice("ensemble_batches", ensemble_batches, kEnsembleBatches,
             "independent: each critic samples its own minibatch; shared: one for all.");
    // The lowest of K target values sinks with K: of five, Q sits far below the return the policy earns
    // (cliff-cheetah's reset critics: 38 below it, against 21 with the lowest of two; docs/results.md).
    v.integer("target_critics", target_critics, {0, 64},
              "M (actor-critics): the critics' target is the lowest of the first M target critics (of all K if "
              "M is 0 or above K); 2: the clipped double-Q target whatever K.");
    v.require(learning_starts <= buffer_size, "learning_starts",
              "= " + std::to_string(learning_starts) + " is more than buffer_size = " + std::to_string(buffer_size) +
                  ": the agent would never learn");
  }
};

}  // namespace lnt
