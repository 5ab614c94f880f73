// A run folder's trained networks without its training state: the config, the
// environment and the agents with only the networks of the latest checkpoint
// loaded (no optimiser, no replay buffer), what lnt eval and render, lnt::Policy,
// lnt::AbortMonitor and `lnt export` start from.
#pragma once

#include <filesystem>
#include <memory>

#include "lnt/config/config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/agent_facets.hpp"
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
// damaged, or the algorithm that cannot give its networks (the NetworkAccess facet).
TrainedRun load_trained_run(const std::filesystem::path& run_folder, const std::filesystem::path& checkpoint = {});

// The networks of an agent load_trained_run gave (its NetworkAccess facet); UserError for one without.
AgentNetworks networks_of(const Agent& agent);

}  // namespace lnt
