// Building agents from their configs.
#include "lnt/agents/agent_factory.hpp"

namespace lnt {

std::string to_string(Algo algo) {
  switch (algo) {
    case Algo::ddqn: return "ddqn";
    case Algo::sac: return "sac";
    case Algo::td3: return "td3";
    case Algo::ddpg: return "ddpg";
  }
  return "?";
}

double discount(const AgentConfig& config) {
  switch (config.algo) {
    case Algo::ddqn: return config.ddqn.gamma;
    case Algo::sac: return config.sac.base.gamma;
    case Algo::td3: return config.td3.base.gamma;
    case Algo::ddpg: return config.ddpg.base.gamma;
  }
  return config.sac.base.gamma;
}

std::unique_ptr<Agent> make_agent(const AgentConfig& config, const Space& observation_space,
                                  const Space& action_space, uint64_t seed, const std::string& name) {
  switch (config.algo) {
    case Algo::ddqn:
      return std::make_unique<DdqnAgent>(config.ddqn, observation_space, action_space, seed, name);
    case Algo::sac:
      return std::make_unique<SacAgent>(config.sac, observation_space, action_space, seed, name);
    case Algo::td3:
      return std::make_unique<Td3Agent>(config.td3, observation_space, action_space, seed, name);
    case Algo::ddpg:
      return std::make_unique<DdpgAgent>(config.ddpg, observation_space, action_space, seed, name);
  }
  return nullptr;
}

}  // namespace lnt
