// Checkpoint archive helpers.
#include "lnt/agents/archive.hpp"

#include <sstream>

namespace lnt::archive {

void write_rng(torch::serialize::OutputArchive& archive, const std::string& key, const std::mt19937_64& rng) {
  std::ostringstream state;
  state << rng;
  archive.write(key, c10::IValue(state.str()));
}

void read_rng(torch::serialize::InputArchive& archive, const std::string& key, std::mt19937_64& rng) {
  c10::IValue state;
  archive.read(key, state);
  std::istringstream in(state.toStringRef());
  in >> rng;
}

}  // namespace lnt::archive
