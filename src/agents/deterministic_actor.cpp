// The deterministic actor of TD3 and DDPG.
#include "lnt/agents/deterministic_actor.hpp"

#include <cmath>

#include "lnt/agents/archive.hpp"
#include "lnt/agents/fused_adam.hpp"

namespace lnt {

DeterministicActor::DeterministicActor(int64_t observation_size, int64_t action_size,
                                       const std::vector<int64_t>& hidden, double learning_rate, uint64_t seed)
    : online(EnsembleMlpOptions{1, observation_size, action_size, hidden, seed}),
      target(EnsembleMlpOptions{1, observation_size, action_size, hidden, seed}),
      action_size_(action_size) {
  target->copy_parameters_from(*online);
  for (auto& p : target->parameters()) p.set_requires_grad(false);
  optimizer = std::make_unique<torch::optim::Adam>(online->parameters(), torch::optim::AdamOptions(learning_rate));
  online_pass_.emplace(*online);
  target_pass_.emplace(*target);
  act_pass_.emplace(*online);
}

const float* DeterministicActor::actions(const float* observations, int64_t n, bool of_target) {
  EnsemblePass& pass = of_target ? *target_pass_ : *online_pass_;
  std::vector<float>& out = of_target ? target_actions_ : online_actions_;
  pass.prepare(n);
  pass.forward(observations, 0, 0, 1);
  if (out.size() < static_cast<size_t>(n * action_size_)) out.resize(static_cast<size_t>(n * action_size_));
  for (int64_t i = 0; i < n * action_size_; ++i) out[static_cast<size_t>(i)] = std::tanh(pass.output(0)[i]);
  return out.data();
}

void DeterministicActor::step(const float* action_grad) {
  EnsemblePass& pass = *online_pass_;
  float* grad = pass.output_grad(0);
  for (int64_t i = 0; i < pass.rows() * action_size_; ++i) {  // through the tanh
    const float a = online_actions_[static_cast<size_t>(i)];
    grad[i] = action_grad[i] * (1.0f - a * a);
  }
  online->define_weight_grads();
  zero_gradients(*optimizer);
  pass.backward(0, 1, /*weight_grads=*/true);
  fused_adam_step(*optimizer);
}

void DeterministicActor::act(const float* observation, float* unit) {
  EnsemblePass& pass = *act_pass_;
  pass.prepare(1);
  pass.forward(observation, 0, 0, 1);
  for (int64_t j = 0; j < action_size_; ++j) unit[j] = std::tanh(pass.output(0)[j]);
}

namespace {

template <class Self, class Archive>
void actor_parts(Self& self, Archive& a) {
  a.part("actor", *self.online);
  a.part("target_actor", *self.target);
  a.part("actor_optimizer", *self.optimizer);
}

}  // namespace

void DeterministicActor::save(archive::Writer& archive) const { actor_parts(*this, archive); }
void DeterministicActor::load(archive::Reader& archive) { actor_parts(*this, archive); }

}  // namespace lnt
