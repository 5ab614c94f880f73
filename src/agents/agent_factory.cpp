// Building agents from their configs.
#include "lnt/agents/agent_factory.hpp"

namespace lnt {

std::string to_string(Algo algo) {
  switch (algo) {
    case Algo::ddqn: return "ddqn";
  }
  return "?";
}

std::unique_ptr<Agent> make_agent(const AgentConfig& config, const Space& observation_space,
                                  const Space& action_space, uint64_t seed, const std::string& name) {
  switch (config.algo) {
    case Algo::ddqn:
      return std::make_unique<DdqnAgent>(config.ddqn, observation_space, action_space, seed, name);
  }
  return nullptr;
}

}  // namespace lnt
