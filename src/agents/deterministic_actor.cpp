// The deterministic actor of TD3 and DDPG.
#include "lnt/agents/deterministic_actor.hpp"

#include "lnt/agents/archive.hpp"

namespace lnt {

DeterministicActor::DeterministicActor(int64_t observation_size, int64_t action_size,
                                       const std::vector<int64_t>& hidden, double learning_rate, uint64_t seed)
    : online(EnsembleMlpOptions{1, observation_size, action_size, hidden, seed}),
      target(EnsembleMlpOptions{1, observation_size, action_size, hidden, seed}) {
  target->copy_parameters_from(*online);
  for (auto& p : target->parameters()) p.set_requires_grad(false);
  optimizer = std::make_unique<torch::optim::Adam>(online->parameters(), torch::optim::AdamOptions(learning_rate));
}

void DeterministicActor::step(const torch::Tensor& loss) {
  optimizer->zero_grad();
  loss.backward();
  optimizer->step();
}

void DeterministicActor::save(torch::serialize::OutputArchive& out) const {
  archive::write(out, "actor", *online);
  archive::write(out, "target_actor", *target);
  archive::write(out, "actor_optimizer", *optimizer);
}

void DeterministicActor::load(torch::serialize::InputArchive& in) {
  archive::read(in, "actor", *online);
  archive::read(in, "target_actor", *target);
  archive::read(in, "actor_optimizer", *optimizer);
}

}  // namespace lnt
