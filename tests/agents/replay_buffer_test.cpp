// Replay storage, wrap-around, sampling layout and save/load (only the filled
// rows are saved; checkpoints of the older, full-capacity format still load).
#include "lnt/agents/replay_buffer.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace lnt {
namespace {

void add(ReplayBuffer& b, float v, bool terminal = false) {
  std::vector<float> o{v, v}, n{v + 1, v + 1};
  b.add(o, Action{static_cast<int64_t>(v), {}}, -v, n, terminal);
}

TEST(ReplayBuffer, OverwritesTheOldestWhenFull) {
  ReplayBuffer b(3, 2, 1);
  for (int i = 0; i < 5; ++i) add(b, static_cast<float>(i));
  EXPECT_EQ(b.size(), 3);
  std::mt19937_64 rng(1);
  const ReplayBatch batch = b.sample(rng, 1, 200, true);
  const torch::Tensor seen = std::get<0>(at::_unique(batch.observations.select(2, 0).flatten()));
  EXPECT_TRUE(torch::equal(std::get<0>(seen.sort()), torch::tensor({2.0f, 3.0f, 4.0f})));
}

TEST(ReplayBuffer, SampledRowsStayConsistent) {
  ReplayBuffer b(10, 2, 1);
  for (int i = 0; i < 10; ++i) add(b, static_cast<float>(i), i % 2 == 0);
  std::mt19937_64 rng(2);
  const ReplayBatch batch = b.sample(rng, 3, 16, true);
  EXPECT_EQ(batch.observations.sizes(), (std::vector<int64_t>{3, 16, 2}));
  EXPECT_EQ(batch.rewards.sizes(), (std::vector<int64_t>{3, 16}));
  const torch::Tensor o = batch.observations.select(2, 0);
  EXPECT_TRUE(torch::equal(batch.next_observations.select(2, 0), o + 1));
  EXPECT_TRUE(torch::equal(batch.rewards, -o));
  EXPECT_TRUE(torch::equal(batch.actions.select(2, 0), o));
  EXPECT_TRUE(torch::equal(batch.terminals, (o.remainder(2) == 0).to(torch::kFloat)));
  // independent members draw different batches; shared ones the same
  EXPECT_FALSE(torch::equal(o[0], o[1]));
  const ReplayBatch shared = b.sample(rng, 3, 16, false);
  EXPECT_TRUE(torch::equal(shared.observations[0], shared.observations[2]));
}

TEST(ReplayBuffer, SamplingIntoABatchDrawsWhatSampleDrawsInTheSameMemory) {
  ReplayBuffer b(10, 2, 1);
  for (int i = 0; i < 10; ++i) add(b, static_cast<float>(i), i % 3 == 0);
  for (bool independent : {true, false}) {
    std::mt19937_64 fresh(7), reused(7);
    ReplayBatch into;
    b.sample_into(reused, 3, 16, independent, into);
    const float* memory = into.observations.data_ptr<float>();
    for (int draw = 0; draw < 3; ++draw) {
      if (draw > 0) b.sample_into(reused, 3, 16, independent, into);
      const ReplayBatch expected = b.sample(fresh, 3, 16, independent);
      EXPECT_TRUE(torch::equal(into.observations, expected.observations));
      EXPECT_TRUE(torch::equal(into.actions, expected.actions));
      EXPECT_TRUE(torch::equal(into.rewards, expected.rewards));
      EXPECT_TRUE(torch::equal(into.next_observations, expected.next_observations));
      EXPECT_TRUE(torch::equal(into.terminals, expected.terminals));
      EXPECT_EQ(into.observations.data_ptr<float>(), memory);  // no new tensors for the same sizes
    }
    EXPECT_EQ(into.observations.sizes(), (std::vector<int64_t>{3, 16, 2}));
    // a shared batch is one block of rows that every member reads
    EXPECT_EQ(into.observations.stride(0), independent ? 32 : 0);
    EXPECT_EQ(fresh(), reused());  // both drew the same numbers
  }
  // other sizes: new tensors of those sizes, and rows still consistent
  std::mt19937_64 rng(3);
  ReplayBatch into;
  b.sample_into(rng, 2, 4, true, into);
  b.sample_into(rng, 1, 8, true, into);
  EXPECT_EQ(into.rewards.sizes(), (std::vector<int64_t>{1, 8}));
  EXPECT_TRUE(torch::equal(into.rewards, -into.observations.select(2, 0)));
  EXPECT_TRUE(torch::equal(into.next_observations, into.observations + 1));
  // a batch of the right shape but another layout (a user's) is replaced, not written through
  ReplayBatch strided;
  strided.observations = torch::zeros({1, 8, 4}).narrow(2, 0, 2);
  const torch::Tensor base = strided.observations;
  b.sample_into(rng, 1, 8, true, strided);
  EXPECT_TRUE(strided.observations.is_contiguous());
  EXPECT_TRUE(torch::equal(base, torch::zeros({1, 8, 2})));
  ReplayBuffer empty(4, 2, 1);
  EXPECT_THROW(empty.sample_into(rng, 1, 2, true, into), std::logic_error);
  EXPECT_THROW(b.sample_into(rng, 0, 2, true, into), std::invalid_argument);
}

TEST(ReplayBuffer, SaveAndLoadRestoreContentsAndPosition) {
  ReplayBuffer a(4, 2, 1), b(4, 2, 1);
  for (int i = 0; i < 6; ++i) add(a, static_cast<float>(i));
  const auto path = std::filesystem::temp_directory_path() / "lnt_replay_test.pt";
  {
    torch::serialize::OutputArchive out;
    a.save(out);
    out.save_to(path.string());
  }
  torch::serialize::InputArchive in;
  in.load_from(path.string());
  b.load(in);
  std::filesystem::remove(path);
  add(a, 10.0f);
  add(b, 10.0f);
  std::mt19937_64 ra(3), rb(3);
  EXPECT_TRUE(torch::equal(a.sample(ra, 1, 32, true).observations, b.sample(rb, 1, 32, true).observations));
  ReplayBuffer wrong(5, 2, 1);
  torch::serialize::InputArchive again;
  EXPECT_THROW(
      {
        torch::serialize::OutputArchive out;
        a.save(out);
        out.save_to(path.string());
        again.load_from(path.string());
        wrong.load(again);
      },
      std::invalid_argument);
  std::filesystem::remove(path);
}

TEST(ReplayBuffer, SavesOnlyTheFilledRowsAndGrowsBackToCapacity) {
  const auto path = std::filesystem::temp_directory_path() / "lnt_replay_partial_test.pt";
  const auto saved_bytes = [&](const ReplayBuffer& buffer) {
    torch::serialize::OutputArchive out;
    buffer.save(out);
    out.save_to(path.string());
    return std::filesystem::file_size(path);
  };
  ReplayBuffer big(100000, 2, 1), a(100000, 2, 1);
  for (int i = 0; i < 3; ++i) add(a, static_cast<float>(i));
  // 100,000 rows of 6 floats would be 2.4 MB; three rows are a few kB of archive
  EXPECT_LT(saved_bytes(a), 20000u);
  torch::serialize::InputArchive in;
  in.load_from(path.string());
  big.load(in);
  EXPECT_EQ(big.size(), 3);
  EXPECT_EQ(big.capacity(), 100000);
  for (int i = 3; i < 8; ++i) {
    add(a, static_cast<float>(i));
    add(big, static_cast<float>(i));
  }
  std::mt19937_64 ra(4), rb(4);
  const ReplayBatch x = a.sample(ra, 2, 64, true), y = big.sample(rb, 2, 64, true);
  EXPECT_TRUE(torch::equal(x.observations, y.observations));
  EXPECT_TRUE(torch::equal(x.terminals, y.terminals));
  std::filesystem::remove(path);
}

TEST(ReplayBuffer, LoadsTheFullCapacityFormatOfOlderCheckpoints) {
  // the layout checkpoints had before: every row, no "capacity" entry
  const auto path = std::filesystem::temp_directory_path() / "lnt_replay_old_test.pt";
  {
    torch::serialize::OutputArchive out;
    torch::Tensor o = torch::zeros({4, 2}), a = torch::zeros({4, 1});
    o.narrow(0, 0, 2).fill_(7.0f);
    out.write("observations", o);
    out.write("next_observations", o + 1);
    out.write("actions", a);
    out.write("rewards", torch::zeros({4}));
    out.write("terminals", torch::zeros({4}));
    out.write("size", torch::tensor(int64_t{2}));
    out.write("next", torch::tensor(int64_t{2}));
    out.save_to(path.string());
  }
  ReplayBuffer b(4, 2, 1);
  torch::serialize::InputArchive in;
  in.load_from(path.string());
  b.load(in);
  EXPECT_EQ(b.size(), 2);
  std::mt19937_64 rng(5);
  EXPECT_TRUE(torch::all(b.sample(rng, 1, 32, true).observations == 7.0f).item<bool>());
  // an older archive of another capacity is refused, as before
  ReplayBuffer other(5, 2, 1);
  torch::serialize::InputArchive again;
  again.load_from(path.string());
  EXPECT_THROW(other.load(again), std::invalid_argument);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace lnt
