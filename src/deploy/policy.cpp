// Loading a policy from a run folder or an export, and acting with it.
#include "lnt/deploy/policy.hpp"

#include <stdexcept>

#include "lnt/core/error.hpp"
#include "lnt/deploy/export_folder.hpp"
#include "lnt/run/trained_run.hpp"

namespace lnt {

Policy::Policy(AgentNetworks networks) : networks_(std::move(networks)) {
  try {
    networks_.check();
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("Policy: ") + e.what());
  }
  if (networks_.policy.weights.empty()) throw UserError("Policy: the networks have no policy");
}

Policy Policy::load(const std::string& path, const std::string& agent) {
  if (agent != "forward" && agent != "reset")
    throw UserError("Policy::load: agent is \"forward\" or \"reset\", not \"" + agent + "\"");
  if (is_export_folder(path)) return Policy(exported_networks(path, read_export_description(path), agent + "_policy"));
  TrainedRun run = load_trained_run(path);
  Agent* chosen = agent == "forward" ? run.forward.get() : run.reset.get();
  if (!chosen) throw UserError("run folder '" + path + "' has no reset agent (it is not a Leave No Trace run)");
  return Policy(networks_of(*chosen));
}

void Policy::act(std::span<const float> observation, Action& action) const {
  if (static_cast<int64_t>(observation.size()) != networks_.observation_space.flat_size())
    throw std::invalid_argument("Policy::act: the observation has " + std::to_string(observation.size()) +
                                " values; the policy reads " + networks_.observation_space.describe());
  networks_.act(observation, action);
}

Action Policy::act(std::span<const float> observation) const {
  Action action = Action::for_space(networks_.action_space);
  act(observation, action);
  return action;
}

}  // namespace lnt
