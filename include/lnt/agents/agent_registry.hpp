// The registry of learning algorithms by name, like the environments'. An
// algorithm is its own header and source (a config struct with a field list,
// an Agent) plus one registration line in agent_registry.cpp; a user's own
// joins with AgentRegistry::global().add(agent_spec<MyConfig, MyAgent>(...)).
#pragma once

#include <any>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "lnt/core/agent.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/registry.hpp"
#include "lnt/core/space.hpp"

namespace lnt {

// One registered algorithm. Its settings travel as std::any holding its own
// config struct; the functions below know that type.
struct AgentSpec {
  std::string name;                                      // The value of `algo` in an agent section.
  std::string description;                               // One line for `lnt keys`.
  std::function<std::any(AgentRole)> defaults;           // Default settings of a forward or reset agent.
  std::function<void(FieldVisitor&, std::any&)> fields;  // The settings' field list.
  std::function<double(const std::any&)> discount;       // gamma of the settings.
  std::function<std::unique_ptr<Agent>(const std::any& settings, const Space& observation_space,
                                       const Space& action_space, uint64_t seed, const std::string& name)>
      make;
};

// The spec of an algorithm whose settings are `Config` (with `fields(FieldVisitor&)`,
// `discount()` and, optionally, `static Config defaults(AgentRole)`) and whose
// agent is `AgentType(const Config&, observation_space, action_space, seed, name)`.
template <class Config, class AgentType>
AgentSpec agent_spec(std::string name, std::string description) {
  AgentSpec spec;
  spec.name = std::move(name);
  spec.description = std::move(description);
  spec.defaults = [](AgentRole role) -> std::any {
    if constexpr (requires { Config::defaults(AgentRole::forward); })
      return Config::defaults(role);
    else
      return Config{};
  };
  spec.fields = [](FieldVisitor& v, std::any& settings) { std::any_cast<Config&>(settings).fields(v); };
  spec.discount = [](const std::any& settings) { return std::any_cast<const Config&>(settings).discount(); };
  spec.make = [](const std::any& settings, const Space& observation_space, const Space& action_space, uint64_t seed,
                 const std::string& agent_name) -> std::unique_ptr<Agent> {
    return std::make_unique<AgentType>(std::any_cast<const Config&>(settings), observation_space, action_space, seed,
                                       agent_name);
  };
  return spec;
}

class AgentRegistry : public Registry<AgentSpec> {
 public:
  AgentRegistry() : Registry("algorithm", "algo") {}
  // The process-wide registry, with the built-in algorithms.
  static AgentRegistry& global();
  // Register an algorithm; throws std::invalid_argument on a duplicate name or a missing function.
  void add(AgentSpec spec);
};

// One agent section: the algorithm's name and its settings.
struct AgentConfig {
  std::string algo;
  std::any settings;  // The registered algorithm's config struct.

  // The algorithm of an agent section without `algo`: Double DQN.
  static constexpr const char* kDefaultAlgo = "ddqn";
  // The default agent section of a role: kDefaultAlgo with its defaults.
  static AgentConfig defaults(AgentRole role);
  // The defaults of algorithm `algo` for `role`; throws ConfigError for an unknown name.
  static AgentConfig of(const std::string& algo, AgentRole role);

  // The settings as their own type; throws std::logic_error when algo's type is another.
  template <class Config>
  Config& settings_as() {
    if (auto* c = std::any_cast<Config>(&settings)) return *c;
    throw std::logic_error("AgentConfig: the settings of '" + algo + "' are not of the type asked for");
  }
  template <class Config>
  const Config& settings_as() const {
    return const_cast<AgentConfig*>(this)->settings_as<Config>();
  }
};

// The discount factor gamma of the configured algorithm.
double discount(const AgentConfig& config);

// Build an agent for the given spaces; `name` ("forward", "reset") names it in messages.
std::unique_ptr<Agent> make_agent(const AgentConfig& config, const Space& observation_space, const Space& action_space,
                                  uint64_t seed, const std::string& name);

}  // namespace lnt
