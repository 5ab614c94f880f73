// SAC's squashed Gaussian by hand against LibTorch's autograd through the same formulas.
#include "lnt/agents/squashed_gaussian.hpp"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "lnt/agents/sac.hpp"

namespace lnt {
namespace {

TEST(SquashedGaussian, SampleAndGradientsMatchAutograd) {
  const int64_t n = 6, a = 3;
  torch::manual_seed(4);
  const torch::Tensor outputs = torch::randn({n, 2 * a}) * 1.5;
  const torch::Tensor noise = torch::randn({n, a});
  const torch::Tensor action_grad = torch::randn({n, a});
  const torch::Tensor log_prob_grad = torch::randn({n});

  // LibTorch: SacAgent's formulas, differentiated by autograd
  const torch::Tensor leaf = outputs.clone().set_requires_grad(true);
  const torch::Tensor mean = leaf.narrow(1, 0, a);
  const torch::Tensor log_std =
      kSacLogStdMin + 0.5 * (kSacLogStdMax - kSacLogStdMin) * (torch::tanh(leaf.narrow(1, a, a)) + 1.0);
  const torch::Tensor u = mean + log_std.exp() * noise;
  const torch::Tensor action = torch::tanh(u);
  const torch::Tensor log_prob = squashed_gaussian_log_prob(u, mean, log_std);
  ((action * action_grad).sum() + (log_prob * log_prob_grad).sum()).backward();

  SquashedGaussian by_hand(a);
  by_hand.sample(outputs.contiguous().data_ptr<float>(), noise.contiguous().data_ptr<float>(), n);
  EXPECT_TRUE(
      torch::allclose(torch::from_blob(const_cast<float*>(by_hand.action()), {n, a}), action.detach(), 1e-5, 1e-6));
  EXPECT_TRUE(
      torch::allclose(torch::from_blob(const_cast<float*>(by_hand.log_prob()), {n}), log_prob.detach(), 1e-4, 1e-5));
  torch::Tensor output_grad = torch::zeros({n, 2 * a});
  by_hand.backward(action_grad.contiguous().data_ptr<float>(), log_prob_grad.contiguous().data_ptr<float>(),
                   output_grad.data_ptr<float>());
  EXPECT_TRUE(torch::allclose(output_grad, leaf.grad(), 1e-4, 1e-5)) << output_grad << leaf.grad();
}

// Far in the tails (|u| large), the log-probability and its slope stay finite.
TEST(SquashedGaussian, StaysFiniteInTheTails) {
  SquashedGaussian g(1);
  const float outputs[] = {30.0f, 5.0f, -30.0f, 5.0f};
  const float noise[] = {3.0f, -3.0f};
  g.sample(outputs, noise, 2);
  const float ones[] = {1.0f, 1.0f};
  float grad[4];
  g.backward(ones, ones, grad);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(std::isfinite(g.log_prob()[i]));
  for (float x : grad) EXPECT_TRUE(std::isfinite(x));
}

}  // namespace
}  // namespace lnt
