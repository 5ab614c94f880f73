// A preallocated, contiguous replay buffer with uniform sampling, one
// independent batch per ensemble member or one batch shared by all.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "lnt/core/space.hpp"

namespace lnt {

// A sampled minibatch, laid out [K, B, ...] for an ensemble of K members.
struct ReplayBatch {
  torch::Tensor observations;       // [K, B, obs] float
  torch::Tensor actions;            // [K, B, act] float (a discrete index as one float)
  torch::Tensor rewards;            // [K, B] float
  torch::Tensor next_observations;  // [K, B, obs] float
  torch::Tensor terminals;          // [K, B] float, 1 for a true terminal
};

// `capacity`, after checking that such a buffer fits in this machine's memory;
// throws ConfigError naming `<agent>.buffer_size` otherwise.
int64_t checked_replay_capacity(int64_t capacity, int64_t observation_size, int64_t action_size,
                                const std::string& agent);

class ReplayBuffer {
 public:
  // Room for `capacity` transitions; the oldest are overwritten first.
  ReplayBuffer(int64_t capacity, int64_t observation_size, int64_t action_size);

  void add(std::span<const float> observation, const Action& action, double reward,
           std::span<const float> next_observation, bool terminal);
  int64_t size() const { return size_; }
  int64_t capacity() const { return capacity_; }

  // Sample `batch` transitions uniformly for each of `members` members:
  // independently per member (`independent`) or one batch shared by all.
  ReplayBatch sample(std::mt19937_64& rng, int64_t members, int64_t batch, bool independent);
  // The same draw as sample() (the same numbers from `rng`), gathered into `out`: its
  // tensors are kept when they already have this draw's shapes, so that a learner
  // sampling the same sizes at every update allocates nothing. `out`'s tensors own
  // their memory (none is shared with the buffer); a shared batch is one block of
  // rows seen by every member through a stride of 0, as sample() gives it.
  void sample_into(std::mt19937_64& rng, int64_t members, int64_t batch, bool independent, ReplayBatch& out);

  // Store and restore contents and position.
  void save(torch::serialize::OutputArchive& archive) const;
  void load(torch::serialize::InputArchive& archive);

 private:
  int64_t capacity_;
  int64_t observation_size_;
  int64_t action_size_;
  int64_t size_ = 0;
  int64_t next_ = 0;
  torch::Tensor observations_, actions_, rewards_, next_observations_, terminals_;
  std::vector<int64_t> indices_;  // scratch for the sampled rows
};

}  // namespace lnt
