// How the failure critic learns (the learning half of a config's [failure]
// section): its settings alone, which a config reads without LibTorch; the
// critic itself is failure_critic.hpp.
#pragma once

#include <cstdint>
#include <vector>

#include "lnt/core/fields.hpp"

namespace lnt {

struct FailureCriticConfig {
  double gamma = 0.9;         // gamma_fail: how far ahead it looks (about 1 / (1 - gamma) steps).
  int64_t ensemble_size = 3;  // K heads.
  std::vector<int64_t> hidden{256, 256};
  double learning_rate = 3e-4;
  double tau = 0.005;
  int64_t batch_size = 256;
  int64_t buffer_size = 1000000;
  int64_t failure_buffer_size = 100000;  // Failure transitions kept apart, to oversample them.
  double failure_fraction = 0.3;         // Share of each minibatch drawn from them, while there are any.
  int64_t learning_starts = 1000;
  int64_t train_every = 1;

  void fields(FieldVisitor& v);
};

}  // namespace lnt
