// Agent configs by algorithm, and the one place that builds an agent from them.
#pragma once

#include <memory>
#include <string>

#include "lnt/agents/ddpg.hpp"
#include "lnt/agents/ddqn.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/agents/td3.hpp"
#include "lnt/core/agent.hpp"

namespace lnt {

// Learning algorithms an agent section may name.
enum class Algo {
  ddqn,  // Double DQN (discrete actions).
  sac,   // Soft Actor-Critic (box actions).
  td3,   // TD3 (box actions).
  ddpg,  // DDPG (box actions).
};

std::string to_string(Algo algo);

// One agent's settings: the algorithm and its hyperparameters.
struct AgentConfig {
  Algo algo = Algo::ddqn;  // Learning algorithm.
  DdqnConfig ddqn;         // Used when algo is ddqn.
  SacConfig sac;           // Used when algo is sac.
  Td3Config td3;           // Used when algo is td3.
  DdpgConfig ddpg;         // Used when algo is ddpg.
};

// The discount factor gamma of the configured algorithm.
double discount(const AgentConfig& config);

// Build an agent for the given spaces; `name` ("forward", "reset") names it in messages.
std::unique_ptr<Agent> make_agent(const AgentConfig& config, const Space& observation_space,
                                  const Space& action_space, uint64_t seed, const std::string& name);

}  // namespace lnt
