// The deterministic actor of TD3 and DDPG.
#include "lnt/agents/deterministic_actor.hpp"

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

void DeterministicActor::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive a, t, o;
  online->save(a);
  target->save(t);
  optimizer->save(o);
  archive.write("actor", a);
  archive.write("target_actor", t);
  archive.write("actor_optimizer", o);
}

void DeterministicActor::load(torch::serialize::InputArchive& archive) {
  torch::serialize::InputArchive a, t, o;
  archive.read("actor", a);
  archive.read("target_actor", t);
  archive.read("actor_optimizer", o);
  online->load(a);
  target->load(t);
  optimizer->load(o);
}

}  // namespace lnt
