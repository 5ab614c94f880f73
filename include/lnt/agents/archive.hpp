// Helpers for the checkpoint archives agents write: a module, an optimiser,
// a replay buffer or a random generator under one key each.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>
#include <string>

#include <torch/torch.h>

namespace lnt::archive {

// Anything with save(OutputArchive&) and load(InputArchive&): modules, optimisers, buffers.
template <class T>
void write(torch::serialize::OutputArchive& archive, const std::string& key, const T& item) {
  torch::serialize::OutputArchive sub;
  item.save(sub);
  archive.write(key, sub);
}

template <class T>
void read(torch::serialize::InputArchive& archive, const std::string& key, T& item) {
  torch::serialize::InputArchive sub;
  archive.read(key, sub);
  item.load(sub);
}

// Write a whole archive to `path`, through memory. A write that fails (a full
// disk) throws IoError naming the file; libtorch's own file writer would
// throw from its destructor instead and end the process.
void save_file(torch::serialize::OutputArchive& archive, const std::string& path);

void write_rng(torch::serialize::OutputArchive& archive, const std::string& key, const std::mt19937_64& rng);
// Integer counters as one long tensor, read back in the same order.
void write_counters(torch::serialize::OutputArchive& archive, const std::string& key,
                    std::initializer_list<int64_t> counters);
void read_counters(torch::serialize::InputArchive& archive, const std::string& key,
                   std::initializer_list<int64_t*> counters);
void read_rng(torch::serialize::InputArchive& archive, const std::string& key, std::mt19937_64& rng);

}  // namespace lnt::archive
