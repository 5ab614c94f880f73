// The checkpoint archives learners write: a module, an optimiser, a replay
// buffer, a generator or counters under one key each. A learner names its
// parts once, in a template over the direction (`parts(self, archive)`),
// which save() runs with a Writer and load() with a Reader.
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

// Writes each part it is given into one archive.
class Writer {
 public:
  explicit Writer(torch::serialize::OutputArchive& out) : out_(out) {}
  // Anything with save(OutputArchive&), in an archive of its own under `key`.
  template <class T>
  void part(const std::string& key, const T& item) {
    write(out_, key, item);
  }
  // Anything with save(Writer&), whose parts go into this archive itself.
  template <class T>
  void parts_of(const T& item) {
    item.save(*this);
  }
  void rng(const std::string& key, const std::mt19937_64& rng) { write_rng(out_, key, rng); }
  template <class... Counter>
  void counters(const std::string& key, const Counter&... counters) {
    write_counters(out_, key, {counters...});
  }
  void count(const std::string& key, const int64_t& value) { out_.write(key, torch::tensor(value)); }
  void tensor(const std::string& key, const torch::Tensor& value) { out_.write(key, value.detach()); }
  // A parameter that an optimiser holds: read back into the same tensor.
  void parameter(const std::string& key, const torch::Tensor& value) { tensor(key, value); }
  void generator(const std::string& key, const at::Generator& generator) { out_.write(key, generator.get_state()); }
  // A nested archive under `key`, whose parts `fill(Writer&)` writes.
  template <class Fill>
  void nested(const std::string& key, Fill&& fill) {
    torch::serialize::OutputArchive sub;
    Writer writer(sub);
    fill(writer);
    out_.write(key, sub);
  }

 private:
  torch::serialize::OutputArchive& out_;
};

// Reads each part it is given back from one archive, under the keys a Writer wrote.
class Reader {
 public:
  explicit Reader(torch::serialize::InputArchive& in) : in_(in) {}
  template <class T>
  void part(const std::string& key, T& item) {
    read(in_, key, item);
  }
  template <class T>
  void parts_of(T& item) {
    item.load(*this);
  }
  void rng(const std::string& key, std::mt19937_64& rng) { read_rng(in_, key, rng); }
  template <class... Counter>
  void counters(const std::string& key, Counter&... counters) {
    read_counters(in_, key, {&counters...});
  }
  void count(const std::string& key, int64_t& value) {
    torch::Tensor t;
    in_.read(key, t);
    value = t.item<int64_t>();
  }
  void tensor(const std::string& key, torch::Tensor& value) { in_.read(key, value); }
  void parameter(const std::string& key, torch::Tensor& value) {
    torch::Tensor read_value;
    in_.read(key, read_value);
    torch::NoGradGuard no_grad;
    value.copy_(read_value);
  }
  void generator(const std::string& key, at::Generator& generator) {
    torch::Tensor state;
    in_.read(key, state);
    generator.set_state(state);
  }
  template <class Fill>
  void nested(const std::string& key, Fill&& fill) {
    torch::serialize::InputArchive sub;
    in_.read(key, sub);
    Reader reader(sub);
    fill(reader);
  }

 private:
  torch::serialize::InputArchive& in_;
};

// The file `path` with the parts that `parts(Writer&)` writes (through save_file).
template <class Parts>
void save_to_file(const std::string& path, Parts&& parts) {
  torch::serialize::OutputArchive out;
  Writer writer(out);
  parts(writer);
  save_file(out, path);
}

// The parts that `parts(Reader&)` reads, from the file `path`.
template <class Parts>
void load_from_file(const std::string& path, Parts&& parts) {
  torch::serialize::InputArchive in;
  in.load_from(path);
  Reader reader(in);
  parts(reader);
}

}  // namespace lnt::archive
