// The algorithm registry and the built-in algorithms: one line each.
#include "lnt/agents/agent_registry.hpp"

#include "lnt/agents/ddpg.hpp"
#include "lnt/agents/ddqn.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/agents/td3.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

namespace {

void register_builtins(AgentRegistry& r) {
  r.add(agent_spec<DdqnConfig, DdqnAgent>("ddqn", "Double DQN (discrete actions)"));
  r.add(agent_spec<SacConfig, SacAgent>("sac", "Soft Actor-Critic (box actions)"));
  r.add(agent_spec<Td3Config, Td3Agent>("td3", "TD3 (box actions)"));
  r.add(agent_spec<DdpgConfig, DdpgAgent>("ddpg", "DDPG (box actions)"));
}

}  // namespace

AgentRegistry& AgentRegistry::global() {
  static AgentRegistry* registry = [] {
    auto* r = new AgentRegistry;
    register_builtins(*r);
    return r;
  }();
  return *registry;
}

void AgentRegistry::add(AgentSpec spec) {
  if (!spec.make || !spec.fields || !spec.defaults || !spec.discount)
    throw std::invalid_argument("the algorithm '" + spec.name + "' lacks one of defaults, fields, discount, make");
  Registry::add(std::move(spec));
}

AgentConfig AgentConfig::of(const std::string& algo, AgentRole role) {
  return {algo, AgentRegistry::global().get(algo).defaults(role)};
}

AgentConfig AgentConfig::defaults(AgentRole role) { return of(kDefaultAlgo, role); }

double discount(const AgentConfig& config) {
  return AgentRegistry::global().get(config.algo).discount(config.settings);
}

std::unique_ptr<Agent> make_agent(const AgentConfig& config, const Space& observation_space, const Space& action_space,
                                  uint64_t seed, const std::string& name) {
  return AgentRegistry::global().get(config.algo).make(config.settings, observation_space, action_space, seed, name);
}

}  // namespace lnt
