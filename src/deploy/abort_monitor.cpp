// Loading a run's abort test from a run folder or an export, and asking it.
#include "lnt/deploy/abort_monitor.hpp"

#include <stdexcept>

#include "lnt/core/error.hpp"
#include "lnt/deploy/export_folder.hpp"
#include "lnt/run/trained_run.hpp"

namespace lnt {

AbortMonitor::AbortMonitor(AgentNetworks reset_networks, AbortRule rule, double q_min)
    : networks_(std::move(reset_networks)), rule_(rule), q_min_(q_min) {
  try {
    networks_.check();
  } catch (const std::invalid_argument& e) {
    throw UserError(std::string("AbortMonitor: ") + e.what());
  }
  if (networks_.critics.weights.empty()) throw UserError("AbortMonitor: the reset networks have no critics");
}

AbortMonitor AbortMonitor::load(const std::string& path) {
  if (is_export_folder(path)) {
    const nlohmann::json description = read_export_description(path);
    AgentNetworks n = exported_networks(path, description, "abort_test");
    const nlohmann::json* test = description.contains("abort_test") ? &description["abort_test"] : nullptr;
    const auto rule =
        test && (*test)["rule"].is_string() ? value_of(kAbortRules, (*test)["rule"].get<std::string>()) : std::nullopt;
    if (!rule || !(*test)["q_min"].is_number())
      throw UserError("'" + path + "/export.json': abort_test has no valid rule and q_min");
    return AbortMonitor(std::move(n), *rule, (*test)["q_min"].get<double>());
  }
  TrainedRun run = load_trained_run(path);
  if (!run.reset) throw UserError("run folder '" + path + "' has no reset agent (it is not a Leave No Trace run)");
  return AbortMonitor(networks_of(*run.reset), run.config.lnt.abort_rule, run.config.lnt.q_min);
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
