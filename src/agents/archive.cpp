// Checkpoint archive helpers.
#include "lnt/agents/archive.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "lnt/core/error.hpp"

namespace lnt::archive {

void save_file(torch::serialize::OutputArchive& archive, const std::string& path) {
  std::ostringstream bytes;
  archive.save_to(bytes);
  const std::string data = std::move(bytes).str();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError("cannot write '" + path + "': " + std::strerror(errno));
  errno = 0;
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out.flush()) throw IoError("cannot write '" + path + "': " + std::strerror(errno ? errno : EIO));
}

void write_rng(torch::serialize::OutputArchive& archive, const std::string& key, const std::mt19937_64& rng) {
  std::ostringstream state;
  state << rng;
  archive.write(key, c10::IValue(state.str()));
}

void write_counters(torch::serialize::OutputArchive& archive, const std::string& key,
                    std::initializer_list<int64_t> counters) {
  archive.write(key, torch::tensor(std::vector<int64_t>(counters), torch::kLong));
}

void read_counters(torch::serialize::InputArchive& archive, const std::string& key,
                   std::initializer_list<int64_t*> counters) {
  torch::Tensor saved;
  archive.read(key, saved);
  if (saved.numel() != static_cast<int64_t>(counters.size()))
    throw std::invalid_argument("checkpoint: '" + key + "' holds " + std::to_string(saved.numel()) + " counters, not " +
                                std::to_string(counters.size()));
  int64_t i = 0;
  for (int64_t* c : counters) *c = saved[i++].item<int64_t>();
}

void read_rng(torch::serialize::InputArchive& archive, const std::string& key, std::mt19937_64& rng) {
  c10::IValue state;
  archive.read(key, state);
  std::istringstream in(state.toStringRef());
  in >> rng;
}

}  // namespace lnt::archive
