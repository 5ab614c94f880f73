// A run folder's trained networks without its training state: the config, the
// environment and the agents with only the networks of the latest checkpoint
// loaded (no optimiser, no replay buffer), what lnt::Policy, lnt::AbortMonitor
// and `lnt export` start from; and the export folder's own description.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "lnt/config/config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/agent_networks.hpp"
#include "lnt/core/environment.hpp"

namespace lnt {

struct TrainedRun {
  ExperimentConfig config;
  std::unique_ptr<Environment> env;
  std::unique_ptr<Agent> forward, reset;  // reset: Leave No Trace runs only
};

// The one loader of a trained run for what only acts and evaluates (lnt eval, render,
// export, lnt::Policy, lnt::AbortMonitor); a resume loads the whole training state
// instead (Session::load_checkpoint). `checkpoint`: a checkpoint folder of the run
// other than its latest (empty: the latest). Loads the plugins the folder records
// first (plugins.txt). Throws UserError naming the folder or file that is missing or
// damaged, or the algorithm that cannot give its networks (Agent::networks,
// Agent::load_networks).
TrainedRun load_trained_run(const std::filesystem::path& run_folder, const std::filesystem::path& checkpoint = {});

// True when `path` is a folder `lnt export` wrote (it holds export.json).
bool is_export_folder(const std::filesystem::path& path);
// An export folder's export.json; throws UserError when it is not one lnt wrote.
nlohmann::json read_export_description(const std::filesystem::path& folder);
// The export's spaces and the network its model `model` ("forward_policy",
// "reset_policy", "abort_test") holds, as the policy or (abort_test) the critics.
// Throws UserError naming what is missing or damaged.
AgentNetworks exported_networks(const std::filesystem::path& folder, const nlohmann::json& description,
                                const std::string& model);

}  // namespace lnt
