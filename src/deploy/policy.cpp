// Loading a policy and an abort monitor from a run folder or an export.
#include "lnt/deploy/policy.hpp"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "lnt/core/error.hpp"
#include "lnt/deploy/export.hpp"
#include "lnt/deploy/onnx_model.hpp"
#include "lnt/deploy/space_json.hpp"

namespace lnt {

namespace fs = std::filesystem;

namespace {

// export.json of an export folder.
nlohmann::json read_export(const fs::path& folder) {
  std::ifstream in(folder / "export.json");
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded() || !json.is_object() || json.value("format", "") != "lnt export 1")
    throw UserError("'" + (folder / "export.json").string() + "' is not an export lnt wrote");
  return json;
}

// The export's spaces and the network of its model `model` (its file named in "models").
AgentNetworks exported(const fs::path& folder, const nlohmann::json& json, const std::string& model,
                       DenseEnsemble AgentNetworks::*slot) {
  if (!json.contains("models") || !json["models"].contains(model))
    throw UserError("the export '" + folder.string() + "' has no " + model + " model" +
                    (model == "forward_policy" ? "" : " (only a Leave No Trace run has a reset agent)"));
  AgentNetworks n;
  n.observation_space = space_from_json(json.at("observation_space"));
  n.action_space = space_from_json(json.at("action_space"));
  n.*slot = read_model_network((folder / json["models"][model].get<std::string>()).string());
  return n;
}

void checked(const AgentNetworks& n, const std::string& from) {
  try {
    n.check();
  } catch (const std::invalid_argument& e) {
    throw UserError("'" + from + "': " + e.what());
  }
}

}  // namespace

Policy::Policy(AgentNetworks networks) : networks_(std::move(networks)) {
  checked(networks_, "Policy");
  if (networks_.policy.weights.empty()) throw UserError("Policy: the networks have no policy");
}

Policy Policy::load(const std::string& path, const std::string& agent) {
  if (agent != "forward" && agent != "reset")
    throw UserError("Policy::load: agent is \"forward\" or \"reset\", not \"" + agent + "\"");
  if (is_export_folder(path)) return Policy(exported(path, read_export(path), agent + "_policy", &AgentNetworks::policy));
  TrainedRun run = load_trained_run(path);
  Agent* chosen = agent == "forward" ? run.forward.get() : run.reset.get();
  if (!chosen) throw UserError("run folder '" + path + "' has no reset agent (it is not a Leave No Trace run)");
  return Policy(*chosen->networks());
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

AbortMonitor::AbortMonitor(AgentNetworks reset_networks, AbortRule rule, double q_min)
    : networks_(std::move(reset_networks)), rule_(rule), q_min_(q_min) {
  checked(networks_, "AbortMonitor");
  if (networks_.critics.weights.empty()) throw UserError("AbortMonitor: the reset networks have no critics");
}

AbortMonitor AbortMonitor::load(const std::string& path) {
  if (is_export_folder(path)) {
    const nlohmann::json json = read_export(path);
    AgentNetworks n = exported(path, json, "abort_test", &AgentNetworks::critics);
    const nlohmann::json& test = json.at("abort_test");
    const auto rule = value_of(kAbortRules, test.value("rule", ""));
    if (!rule || !test.contains("q_min") || !test["q_min"].is_number())
      throw UserError("'" + path + "/export.json': abort_test has no valid rule and q_min");
    return AbortMonitor(std::move(n), *rule, test["q_min"].get<double>());
  }
  TrainedRun run = load_trained_run(path);
  if (!run.reset) throw UserError("run folder '" + path + "' has no reset agent (it is not a Leave No Trace run)");
  return AbortMonitor(*run.reset->networks(), run.config.lnt.abort_rule, run.config.lnt.q_min);
}

void AbortMonitor::check_inputs(std::span<const float> observation, const Action& action) const {
  const Space& a = networks_.action_space;
  if (static_cast<int64_t>(observation.size()) != networks_.observation_space.flat_size())
    throw std::invalid_argument("AbortMonitor: the observation has " + std::to_string(observation.size()) +
                                " values; the critics read " + networks_.observation_space.describe());
  if (a.is_discrete() ? (action.index < 0 || action.index >= a.n)
                      : static_cast<int64_t>(action.values.size()) != a.flat_size())
    throw std::invalid_argument("AbortMonitor: the action does not belong to " + a.describe());
}

std::vector<float> AbortMonitor::q_values(std::span<const float> observation, const Action& action) const {
  check_inputs(observation, action);
  std::vector<float> values(static_cast<size_t>(networks_.critics.members));
  networks_.q_values(observation, action, values);
  return values;
}

bool AbortMonitor::should_abort(std::span<const float> observation, const Action& action) const {
  return lnt::should_abort(rule_, q_values(observation, action), q_min_);
}

}  // namespace lnt
