// The seeds a run derives from its run.seed, one per consumer: run seed s
// gives consumer u the seed 1000 s + u, so that no two generators of a run
// share a stream. Evaluation episode e takes 1000 s + 4 + e: a run of seed s
// meets the seeds of run s + 1 only beyond 996 evaluation episodes.
#pragma once

#include <cstdint>

namespace lnt {

enum class SeedUse : uint64_t {
  failure_critic = 0,  // The failure critic's heads and minibatches.
  forward_agent = 1,   // The forward agent's networks, exploration and minibatches.
  reset_agent = 2,     // The reset agent's.
  trainer = 3,         // The trainer: hard-reset placements and stabilising candidates.
  evaluation = 4,      // Deployed evaluations: episode e (from 0) of each takes this seed + e.
  acting_copies = 5,   // The real-time loop's acting copies: this seed + 0, 1 (forward), + 2, 3 (reset); 6-8 taken.
};

inline uint64_t derived_seed(int64_t run_seed, SeedUse use) {
  return static_cast<uint64_t>(run_seed) * 1000 + static_cast<uint64_t>(use);
}

}  // namespace lnt
