// Soft Actor-Critic: a tanh-squashed Gaussian policy, K critics whose minimum
// forms the target, and automatic tuning of the entropy coefficient.
#pragma once

#include <optional>

#include "lnt/agents/actor_critic.hpp"
#include "lnt/agents/squashed_gaussian.hpp"

namespace lnt {

// SAC hyperparameters (defaults: the usual 256-256, lr 3e-4, batch 256, tau 0.005).
struct SacConfig {
  ActorCriticConfig base;
  double alpha_learning_rate = 3e-4;
  double initial_alpha = 1.0;
  bool autotune = true;
  double target_entropy = kUnset;
  // Whether the critics' target carries the entropy bonus of the steps ahead
  // (-alpha log pi), as in standard SAC. Without it they estimate the plain
  // return of the stochastic policy, on the reward's own scale: what a reset
  // critic compared with Q_min must be (the bonus alone is worth about
  // alpha * target_entropy / (1 - gamma), -400 alpha on the walker). So a
  // reset agent's default is false.
  bool backup_entropy = true;

  // The defaults of a forward or a reset agent.
  static SacConfig defaults(AgentRole role) {
    SacConfig c;
    c.backup_entropy = role == AgentRole::forward;
    return c;
  }
  void fields(FieldVisitor& v) {
    base.fields(v);
    v.number("alpha_learning_rate", alpha_learning_rate, {0.0, 1.0, true}, "Adam step size of log alpha.");
    v.number("initial_alpha", initial_alpha, {0.0, 1e6, true}, "Entropy coefficient alpha at the start.");
    v.boolean("autotune", autotune, "Tune alpha towards the target entropy.");
    v.optional_number("target_entropy", target_entropy,
                      "Target entropy of the autotuning; unset: minus the number of action dimensions.");
    v.boolean("backup_entropy", backup_entropy,
              "The critics' target carries the entropy bonus (standard SAC); a reset agent's default is false, "
              "so that its critic is on the reset reward's scale, as Q_min is.");
  }
  double discount() const { return base.replay.gamma; }
};

// log N(u; mean, std) - log(1 - tanh(u)^2), summed over the last dimension:
// the log-probability of a = tanh(u) (numerically stable form).
torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std);

class SacAgent : public ActorCriticAgent {
 public:
  SacAgent(const SacConfig& config, const Space& observation_space, const Space& action_space, uint64_t seed,
           std::string name);

  // The entropy coefficient alpha.
  double alpha() const { return log_alpha_.exp().item<double>(); }

  // A reparameterised action and its log-probability for observations [N, obs].
  struct Sample {
    torch::Tensor action;    // [N, act] in (-1, 1)
    torch::Tensor log_prob;  // [N]
  };
  Sample sample(const torch::Tensor& observations);
  // The target (actor and K target critics on s'), the critic step (K forward
  // and backward) and the actor step (actor forward and backward; K critics
  // forward and back to the actions only).
  double update_flops() const override;

 protected:
  torch::Tensor policy(const torch::Tensor& observations, bool explore) override;
  void act_unit(const float* observation, bool explore, float* unit) override;  // By hand.
  double learn(const ReplayBatch& batch) override;
  std::unique_ptr<ActorCriticAgent> unbuffered_twin(uint64_t seed) const override;
  const EnsembleMlpImpl& policy_network() const override { return *actor_; }
  void save_algorithm(archive::Writer& archive) const override;
  void load_algorithm(archive::Reader& archive) override;
  // The parts both of them name, once.
  template <class Self, class Archive>
  static void algorithm_parts(Self& self, Archive& archive);

 private:
  // Mean and log std of the Gaussian before squashing, [N, act] each.
  std::pair<torch::Tensor, torch::Tensor> gaussian(const torch::Tensor& observations);
  // Standard normal draws [n, act] into `noise` (resized if needed), as sample() makes them.
  void draw_noise(torch::Tensor& noise, int64_t n);
  // By hand: a ~ pi(.|s) at contiguous observations [n, obs] into `sample` with the given noise,
  // through `pass` (prepared for n rows), which keeps the activations for the actor's backward.
  static void sample_by_hand(EnsemblePass& pass, const torch::Tensor& observations, const torch::Tensor& noise,
                             SquashedGaussian& sample);
  // learn()'s four parts, in their order: a' ~ pi(s') and a ~ pi(s); the critics' step toward
  // r + gamma (1 - d) (min_k Q'_k(s', a') - alpha log pi(a'|s')), returning its loss; the actor's
  // step with the critics' target averaging; the temperature's step.
  void sample_policies(const torch::Tensor& next_observations, const torch::Tensor& observations);
  double step_critics_to_soft_target(const ReplayBatch& batch, const torch::Tensor& next_observations, float alpha);
  void step_actor(const torch::Tensor& observations, float alpha);
  void step_temperature(int64_t n);

  SacConfig sac_;
  double target_entropy_;
  EnsembleMlp actor_;
  std::unique_ptr<torch::optim::Adam> actor_optimizer_;
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Adam> alpha_optimizer_;
  at::Generator generator_;  // Noise of the policy's samples.

  // The update's passes, written by hand (learn()), and acting's (act_unit()).
  std::optional<EnsemblePass> actor_pass_, next_pass_;  // The actor on s (kept for its backward), on s'
  SquashedGaussian next_sample_, now_sample_;           // a' ~ pi(s') for the target; a ~ pi(s) for the actor's loss
  std::optional<EnsemblePass> act_pass_;                // The actor on one observation, for act_unit().
  SquashedGaussian act_sample_;
  torch::Tensor act_noise_, next_noise_, noise_;  // Standard normal draws, [1, act] and [M*B, act]
  std::vector<float> soft_values_;                // [M*B] min_k Q'_k(s', a') - alpha log pi(a'|s')
  std::vector<float> log_prob_grad_;              // [M*B] dLoss/dlog pi
};

}  // namespace lnt
