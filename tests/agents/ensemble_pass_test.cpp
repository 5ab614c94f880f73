// The hand-written passes and Adam against LibTorch: forward values, weight and
// input gradients from autograd, member ranges, and torch::optim::Adam's steps,
// on one thread or shared between two.
#include "lnt/agents/ensemble_pass.hpp"
#include "lnt/agents/fused_adam.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "support/work_shares.hpp"

namespace lnt {
namespace {

// Forward and backward of members [first, first + count) through the hand-written pass,
// against autograd through the same net, for per-member and shared inputs.
void expect_pass_matches_autograd(bool shared_input, int64_t first, int64_t count) {
  const int64_t k = 3, rows = 7, in = 5;
  EnsembleMlp net(EnsembleMlpOptions{k, in, 2, {16, 8}, 3});
  torch::manual_seed(11);
  const torch::Tensor x = shared_input ? torch::randn({rows, in}) : torch::randn({k, rows, in});
  const torch::Tensor upstream = torch::randn({k, rows, 2});  // dLoss/dOutput

  // LibTorch: the loss sum(output * upstream) over the members of the range
  net->define_weight_grads();
  for (auto& p : net->parameters()) p.mutable_grad().zero_();
  torch::Tensor leaf = x.clone().set_requires_grad(true);
  const torch::Tensor y = net->forward(leaf).narrow(0, first, count);
  (y * upstream.narrow(0, first, count)).sum().backward();
  std::vector<torch::Tensor> autograd_grads;
  for (auto& p : net->parameters()) autograd_grads.push_back(p.grad().clone());
  const torch::Tensor autograd_input_grad = leaf.grad().clone();

  // by hand
  for (auto& p : net->parameters()) p.mutable_grad().zero_();
  EnsemblePass pass(*net);
  pass.prepare(rows);
  const torch::Tensor input = x.contiguous();
  pass.forward(input.data_ptr<float>(), shared_input ? 0 : rows * in, first, count);
  for (int64_t m = first; m < first + count; ++m) {
    const torch::Tensor out = torch::from_blob(const_cast<float*>(pass.output(m)), {rows, 2});
    EXPECT_TRUE(torch::allclose(out, y[m - first].detach(), 1e-5, 1e-6)) << "member " << m;
    std::copy_n(upstream[m].contiguous().data_ptr<float>(), rows * 2, pass.output_grad(m));
  }
  torch::Tensor input_grad = torch::zeros({count, rows, in});
  pass.backward(first, count, /*weight_grads=*/true, input_grad.data_ptr<float>(), rows * in);
  const auto params = net->parameters();
  for (size_t i = 0; i < params.size(); ++i)
    EXPECT_TRUE(torch::allclose(params[i].grad(), autograd_grads[i], 1e-4, 1e-6)) << "parameter " << i;
  const torch::Tensor expected_input_grad =
      shared_input ? autograd_input_grad : autograd_input_grad.narrow(0, first, count);
  EXPECT_TRUE(torch::allclose(shared_input ? input_grad.sum(0) : input_grad, expected_input_grad, 1e-4, 1e-6));
}

TEST(EnsemblePass, MatchesAutogradOnPerMemberBatches) { expect_pass_matches_autograd(false, 0, 3); }
TEST(EnsemblePass, MatchesAutogradOnOneSharedBatch) { expect_pass_matches_autograd(true, 0, 3); }
TEST(EnsemblePass, AMemberRangeTouchesOnlyItsMembers) {
  expect_pass_matches_autograd(false, 1, 2);
  expect_pass_matches_autograd(true, 2, 1);
}

TEST(EnsemblePass, TheWorkspaceGrowsAndShrinksWithTheBatch) {
  EnsembleMlp net(EnsembleMlpOptions{2, 3, 1, {4}, 1});
  EnsemblePass pass(*net);
  for (int64_t rows : {2, 9, 4}) {
    pass.prepare(rows);
    const torch::Tensor x = torch::randn({rows, 3});
    pass.forward(x.data_ptr<float>(), 0, 0, 2);
    const torch::Tensor expected = net->forward(x).detach();
    for (int64_t m = 0; m < 2; ++m)
      EXPECT_TRUE(
          torch::allclose(torch::from_blob(const_cast<float*>(pass.output(m)), {rows, 1}), expected[m], 1e-5, 1e-6));
  }
  EXPECT_THROW(pass.prepare(0), std::invalid_argument);
  EXPECT_THROW(pass.forward(nullptr, 0, 1, 2), std::invalid_argument);
}

// Twenty steps of the fused Adam land where torch::optim::Adam's land, from the same
// gradients; its state is the optimiser's own, so a saved optimiser carries on either way.
TEST(FusedAdam, FollowsLibTorchsAdam) {
  torch::manual_seed(5);
  const torch::Tensor start = torch::randn({4, 3});
  torch::Tensor a = start.clone().set_requires_grad(true), b = start.clone().set_requires_grad(true);
  torch::optim::Adam reference({a}, torch::optim::AdamOptions(0.01));
  torch::optim::Adam fused({b}, torch::optim::AdamOptions(0.01));
  for (int step = 0; step < 20; ++step) {
    const torch::Tensor grad = torch::randn({4, 3});
    a.mutable_grad() = grad.clone();
    b.mutable_grad() = grad.clone();
    reference.step();
    fused_adam_step(fused);
  }
  EXPECT_TRUE(torch::allclose(a, b, 1e-5, 1e-6));
  const auto& state =
      static_cast<torch::optim::AdamParamState&>(*fused.state().at(c10::guts::to_string(b.unsafeGetTensorImpl())));
  EXPECT_EQ(state.step(), 20);
  zero_gradients(fused);
  EXPECT_EQ(b.grad().abs().sum().item<float>(), 0.0f);

  torch::optim::Adam with_decay({b}, torch::optim::AdamOptions(0.01).weight_decay(0.1));
  EXPECT_THROW(fused_adam_step(with_decay), std::invalid_argument);
}

// Adam's step cut into pieces, half of them on another thread, moves every parameter and
// moment as the step on one thread does, to the last bit, tensor boundaries inside pieces and all.
TEST(FusedAdam, AStepSharedBetweenThreadsIsTheStepOnOne) {
  torch::manual_seed(6);
  std::vector<torch::Tensor> alone, shared;
  for (int64_t n : {100000, 37, 50001}) {
    const torch::Tensor start = torch::randn({n});
    alone.push_back(start.clone().set_requires_grad(true));
    shared.push_back(start.clone().set_requires_grad(true));
  }
  torch::optim::Adam one(alone, torch::optim::AdamOptions(0.01)), two(shared, torch::optim::AdamOptions(0.01));
  testing::OddMembersElsewhere odd_pieces_elsewhere;
  for (int step = 0; step < 3; ++step) {
    for (size_t i = 0; i < alone.size(); ++i) {
      const torch::Tensor grad = torch::randn_like(alone[i]);
      alone[i].mutable_grad() = grad.clone();
      shared[i].mutable_grad() = grad.clone();
    }
    fused_adam_step(one);
    fused_adam_step(two, &odd_pieces_elsewhere);
  }
  for (size_t i = 0; i < alone.size(); ++i) {
    EXPECT_TRUE(torch::equal(alone[i], shared[i])) << "tensor " << i;
    auto moments = [](torch::optim::Adam& o, const torch::Tensor& p) -> torch::optim::AdamParamState& {
      return static_cast<torch::optim::AdamParamState&>(*o.state().at(c10::guts::to_string(p.unsafeGetTensorImpl())));
    };
    EXPECT_TRUE(torch::equal(moments(one, alone[i]).exp_avg_sq(), moments(two, shared[i]).exp_avg_sq()));
    EXPECT_EQ(moments(two, shared[i]).step(), 3);
  }
}

}  // namespace
}  // namespace lnt
