// Replay buffer storage and sampling.
#include "lnt/agents/replay_buffer.hpp"

#include <unistd.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "lnt/core/error.hpp"

namespace lnt {

int64_t checked_replay_capacity(int64_t capacity, int64_t observation_size, int64_t action_size,
                                const std::string& agent) {
  // observation and next observation, action, reward, terminal: floats
  const double bytes =
      static_cast<double>(capacity) * static_cast<double>(2 * observation_size + action_size + 2) * 4.0;
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && bytes > 0.8 * memory) {
    std::ostringstream m;
    m << agent << ".buffer_size = " << capacity << " needs " << bytes / (1 << 30)
      << " GiB for this environment's observations; this machine has " << memory / (1 << 30) << " GiB";
    throw ConfigError(m.str());
  }
  return capacity;
}

ReplayBuffer::ReplayBuffer(int64_t capacity, int64_t observation_size, int64_t action_size)
    : capacity_(capacity), observation_size_(observation_size), action_size_(action_size) {
  if (capacity < 1) throw std::invalid_argument("ReplayBuffer: capacity must be >= 1");
  observations_ = torch::zeros({capacity, observation_size});
  next_observations_ = torch::zeros({capacity, observation_size});
  actions_ = torch::zeros({capacity, action_size});
  rewards_ = torch::zeros({capacity});
  terminals_ = torch::zeros({capacity});
}

void ReplayBuffer::add(std::span<const float> observation, const Action& action, double reward,
                       std::span<const float> next_observation, bool terminal) {
  const int64_t i = next_;
  std::copy(observation.begin(), observation.end(), observations_.data_ptr<float>() + i * observation_size_);
  std::copy(next_observation.begin(), next_observation.end(),
            next_observations_.data_ptr<float>() + i * observation_size_);
  float* a = actions_.data_ptr<float>() + i * action_size_;
  if (action.values.empty())
    a[0] = static_cast<float>(action.index);
  else
    std::copy(action.values.begin(), action.values.end(), a);
  rewards_.data_ptr<float>()[i] = static_cast<float>(reward);
  terminals_.data_ptr<float>()[i] = terminal ? 1.0f : 0.0f;
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

namespace {

// A [members, batch, width...] tensor: contiguous per member, or one [batch, width...]
// block that every member reads (stride 0).
torch::Tensor batch_tensor(int64_t members, int64_t batch, int64_t width, bool vector_rows, bool independent) {
  std::vector<int64_t> shape{independent ? members : 1, batch};
  if (vector_rows) shape.push_back(width);
  torch::Tensor t = torch::empty(shape);
  if (independent) return t;
  shape[0] = members;
  return t.expand(shape);
}

bool has_layout(const torch::Tensor& t, int64_t members, int64_t batch, int64_t width, bool vector_rows,
                bool independent) {
  if (!t.defined() || t.dim() != (vector_rows ? 3 : 2) || t.size(0) != members || t.size(1) != batch) return false;
  if (vector_rows && t.size(2) != width) return false;
  const int64_t row = vector_rows ? width : 1;
  if (vector_rows && t.stride(2) != 1) return false;
  return t.stride(1) == row && t.stride(0) == (independent ? batch * row : 0);
}

// rows idx[0..n) of `source` ([capacity, width] or [capacity]) into `to`'s memory, row after row
void gather_rows(const torch::Tensor& source, const int64_t* idx, int64_t n, int64_t width, torch::Tensor& to) {
  const float* from = source.data_ptr<float>();
  float* row = to.data_ptr<float>();
  if (width == 1) {
    for (int64_t i = 0; i < n; ++i) row[i] = from[idx[i]];
    return;
  }
  for (int64_t i = 0; i < n; ++i, row += width) std::copy_n(from + idx[i] * width, width, row);
}

}  // namespace

ReplayBatch ReplayBuffer::sample(std::mt19937_64& rng, int64_t members, int64_t batch, bool independent) {
  ReplayBatch out;
  sample_into(rng, members, batch, independent, out);
  return out;
}

void ReplayBuffer::sample_into(std::mt19937_64& rng, int64_t members, int64_t batch, bool independent,
                               ReplayBatch& out) {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  if (members < 1 || batch < 1) throw std::invalid_argument("ReplayBuffer::sample: members and batch must be >= 1");
  const int64_t drawn = independent ? members * batch : batch;
  if (indices_.size() != static_cast<size_t>(drawn)) indices_.resize(static_cast<size_t>(drawn));
  std::uniform_int_distribution<int64_t> pick(0, size_ - 1);
  for (int64_t& i : indices_) i = pick(rng);

  const auto fill = [&](torch::Tensor& to, const torch::Tensor& source, int64_t width, bool vector_rows) {
    if (!has_layout(to, members, batch, width, vector_rows, independent))
      to = batch_tensor(members, batch, width, vector_rows, independent);
    gather_rows(source, indices_.data(), drawn, width, to);
  };
  fill(out.observations, observations_, observation_size_, true);
  fill(out.actions, actions_, action_size_, true);
  fill(out.rewards, rewards_, 1, false);
  fill(out.next_observations, next_observations_, observation_size_, true);
  fill(out.terminals, terminals_, 1, false);
}

void ReplayBuffer::save(torch::serialize::OutputArchive& archive) const {
  // only the filled rows [0, size): a checkpoint grows with the data, not with
  // buffer_size (a copy, since an archive stores a view's whole storage)
  const auto filled = [this](const torch::Tensor& t) { return t.narrow(0, 0, size_).clone(); };
  archive.write("observations", filled(observations_));
  archive.write("next_observations", filled(next_observations_));
  archive.write("actions", filled(actions_));
  archive.write("rewards", filled(rewards_));
  archive.write("terminals", filled(terminals_));
  archive.write("size", torch::tensor(size_));
  archive.write("next", torch::tensor(next_));
  archive.write("capacity", torch::tensor(capacity_));
}

void ReplayBuffer::load(torch::serialize::InputArchive& archive) {
  // read into fresh tensors, check, then take them: a mismatch leaves the buffer as it was
  torch::Tensor observations, next_observations, actions, rewards, terminals, size, next, capacity;
  archive.read("observations", observations);
  archive.read("next_observations", next_observations);
  archive.read("actions", actions);
  archive.read("rewards", rewards);
  archive.read("terminals", terminals);
  archive.read("size", size);
  archive.read("next", next);
  // checkpoints written before the filled-rows format hold every row and no capacity
  const bool filled_rows = archive.try_read("capacity", capacity);
  if (filled_rows && capacity.item<int64_t>() != capacity_)
    throw std::invalid_argument("ReplayBuffer::load: the buffer was saved with buffer_size " +
                                std::to_string(capacity.item<int64_t>()) + ", this one has " +
                                std::to_string(capacity_));
  const int64_t saved_size = size.item<int64_t>(), saved_next = next.item<int64_t>();
  // until the ring is full, the next row is the first free one
  if (saved_size < 0 || saved_size > capacity_ || saved_next < 0 || saved_next >= capacity_ ||
      (saved_size < capacity_ && saved_next != saved_size))
    throw std::invalid_argument("ReplayBuffer::load: the saved position is out of range");
  const int64_t rows = filled_rows ? saved_size : capacity_;
  const auto is = [](const torch::Tensor& t, std::vector<int64_t> shape) {
    return t.scalar_type() == torch::kFloat && t.sizes() == c10::IntArrayRef(shape);
  };
  if (!is(observations, {rows, observation_size_}) || !is(next_observations, {rows, observation_size_}) ||
      !is(actions, {rows, action_size_}) || !is(rewards, {rows}) || !is(terminals, {rows}))
    throw std::invalid_argument("ReplayBuffer::load: the saved buffer has another shape");
  // back to full capacity: rows past the filled ones are zero, as in a new buffer
  const auto widened = [&](const torch::Tensor& t) {
    if (rows == capacity_) return t.contiguous();
    std::vector<int64_t> shape(t.sizes().begin(), t.sizes().end());
    shape[0] = capacity_;
    torch::Tensor full = torch::zeros(shape);
    full.narrow(0, 0, rows).copy_(t);
    return full;
  };
  observations_ = widened(observations);
  next_observations_ = widened(next_observations);
  actions_ = widened(actions);
  rewards_ = widened(rewards);
  terminals_ = widened(terminals);
  size_ = saved_size;
  next_ = saved_next;
}

}  // namespace lnt
