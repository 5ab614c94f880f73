// The batched ensemble: shapes, independent members and gradients.
#include "lnt/agents/ensemble_mlp.hpp"

#include <gtest/gtest.h>

namespace lnt {
namespace {

TEST(EnsembleMlp, ShapesForSharedAndPerMemberBatches) {
  EnsembleMlp net(EnsembleMlpOptions{3, 5, 2, {8, 8}, 1});
  EXPECT_EQ(net->forward(torch::randn({4, 5})).sizes(), (std::vector<int64_t>{3, 4, 2}));
  EXPECT_EQ(net->forward(torch::randn({3, 7, 5})).sizes(), (std::vector<int64_t>{3, 7, 2}));
}

TEST(EnsembleMlp, MembersAreInitialisedDifferentlyAndSeedsRepeat) {
  EnsembleMlp a(EnsembleMlpOptions{2, 4, 3, {16}, 7});
  EnsembleMlp b(EnsembleMlpOptions{2, 4, 3, {16}, 7});
  const torch::Tensor x = torch::randn({5, 4});
  const torch::Tensor ya = a->forward(x), yb = b->forward(x);
  EXPECT_TRUE(torch::equal(ya, yb));
  EXPECT_FALSE(torch::allclose(ya[0], ya[1]));
}

// A loss on member 0 alone leaves the other members' gradients at zero.
TEST(EnsembleMlp, MembersGetIndependentGradients) {
  EnsembleMlp net(EnsembleMlpOptions{3, 4, 2, {8}, 2});
  net->forward(torch::randn({6, 4})).select(0, 0).pow(2).sum().backward();
  for (const auto& p : net->parameters()) {
    EXPECT_GT(p.grad()[0].abs().sum().item<float>(), 0.0f);
    EXPECT_EQ(p.grad()[1].abs().sum().item<float>(), 0.0f);
    EXPECT_EQ(p.grad()[2].abs().sum().item<float>(), 0.0f);
  }
}

// Each member computes exactly what a plain MLP with its weights computes.
TEST(EnsembleMlp, MemberEqualsItsOwnPlainNetwork) {
  EnsembleMlp net(EnsembleMlpOptions{2, 3, 2, {4}, 5});
  auto params = net->named_parameters();
  const torch::Tensor x = torch::randn({5, 3});
  const torch::Tensor y = net->forward(x);
  for (int k = 0; k < 2; ++k) {
    torch::Tensor h = torch::relu(x.matmul(params["w0"][k]) + params["b0"][k]);
    torch::Tensor out = h.matmul(params["w1"][k]) + params["b1"][k];
    EXPECT_TRUE(torch::allclose(y[k], out, 1e-5, 1e-6));
  }
}

// Members taken range by range compute, bit for bit, what the whole ensemble does, and
// their gradients add into the ensemble's own, member by member the same.
TEST(EnsembleMlp, MemberRangesGiveTheWholeEnsemblesValuesAndGradients) {
  torch::set_num_threads(1);
  EnsembleMlp whole(EnsembleMlpOptions{5, 24, 1, {64, 64}, 3}), cut(EnsembleMlpOptions{5, 24, 1, {64, 64}, 3});
  const torch::Tensor x = torch::randn({5, 32, 24}), target = torch::randn({5, 32, 1});
  const torch::Tensor y = whole->forward(x);
  (y - target).pow(2).mean(1).sum().backward();
  for (auto& p : cut->parameters()) p.mutable_grad() = torch::zeros_like(p);
  for (const auto& [first, count] : std::vector<std::pair<int64_t, int64_t>>{{3, 2}, {0, 1}, {1, 2}}) {
    const torch::Tensor part = cut->forward_members(x.narrow(0, first, count), first, count, WeightGrad::accumulate);
    EXPECT_TRUE(torch::equal(part, y.narrow(0, first, count))) << "members " << first << "+" << count;
    (part - target.narrow(0, first, count)).pow(2).mean(1).sum().backward();
  }
  const auto w = whole->parameters(), c = cut->parameters();
  for (size_t i = 0; i < w.size(); ++i) EXPECT_TRUE(torch::equal(w[i].grad(), c[i].grad())) << "parameter " << i;
  // without gradients to the weights, the inputs still get theirs
  const torch::Tensor input = torch::randn({7, 24}).requires_grad_();
  cut->forward_members(input, 2, 3, WeightGrad::none).sum().backward();
  EXPECT_TRUE(input.grad().defined());
  EXPECT_THROW(cut->forward_members(input, 4, 2, WeightGrad::none), std::invalid_argument);
}

TEST(EnsembleMlp, CopyParameters) {
  EnsembleMlp a(EnsembleMlpOptions{2, 3, 2, {4}, 5}), b(EnsembleMlpOptions{2, 3, 2, {4}, 6});
  b->copy_parameters_from(*a);
  const torch::Tensor x = torch::randn({2, 3});
  EXPECT_TRUE(torch::equal(a->forward(x), b->forward(x)));
}

}  // namespace
}  // namespace lnt
