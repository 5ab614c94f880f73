// Loading a run's trained networks alone: no optimiser, no replay buffer.
#include "lnt/run/trained_run.hpp"

#include <fstream>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/envs/python_envs.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {

namespace fs = std::filesystem;

namespace {

// The run's config with the agents' replay buffers at one transition: loading
// only the networks needs none. A config whose agents have no such keys is read as it is.
ExperimentConfig config_without_buffers(const fs::path& config_file) {
  const ReadingRunFolder record;  // its env.python is imported only when named or trusted
  const std::vector<std::string> overrides{"forward.buffer_size=1", "forward.learning_starts=0", "reset.buffer_size=1",
                                           "reset.learning_starts=0"};
  try {
    return load_config(config_file.string(), overrides);
  } catch (const ConfigError&) {
    return load_config(config_file.string());
  }
}

std::unique_ptr<Agent> trained_agent(const AgentConfig& config, const Environment& env, const fs::path& file,
                                     const std::string& role) {
  auto agent = make_agent(config, env.observation_space(), env.action_space(), 0, role);
  if (!fs::exists(file)) throw UserError("the run has no checkpoint file '" + file.string() + "'");
  NetworkAccess* access = facet<NetworkAccess>(*agent);
  bool loaded = false;
  try {
    loaded = access && access->load_networks(file.string());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw UserError("cannot read the networks of '" + file.string() + "': " + what.substr(0, what.find('\n')));
  }
  if (!loaded || !access->networks())
    throw UserError("algorithm '" + config.algo + "' of the " + role +
                    " agent does not give its networks (the NetworkAccess facet, lnt/core/agent_facets.hpp)");
  return agent;
}

}  // namespace

AgentNetworks networks_of(const Agent& agent) {
  const NetworkAccess* access = facet<NetworkAccess>(agent);
  std::optional<AgentNetworks> networks = access ? access->networks() : std::nullopt;
  if (!networks) throw UserError("this agent does not give its networks (the NetworkAccess facet)");
  return *networks;
}

TrainedRun load_trained_run(const fs::path& folder, const fs::path& checkpoint) {
  const fs::path config_file = RunFolder(folder).config();
  if (!fs::exists(config_file)) throw UserError("'" + folder.string() + "' is not a run folder (no config.toml)");
  const fs::path checkpoints = checkpoint.empty() ? checkpoint_dir(folder, CheckpointGeneration::latest) : checkpoint;
  if (!fs::exists(checkpoints))
    throw UserError("run folder '" + folder.string() + "' has no checkpoint " + checkpoints.string());
  verify_checkpoint(checkpoints);
  load_recorded_plugins(folder);  // the run's environment may come from a plugin
  TrainedRun run;
  run.config = config_without_buffers(config_file);
  run.env = make_environment(run.config.env);
  run.forward = trained_agent(run.config.forward, *run.env, checkpoints / "forward.pt", "forward");
  if (run.config.lnt.mode == Mode::lnt)
    run.reset = trained_agent(run.config.reset, *run.env, checkpoints / "reset.pt", "reset");
  return run;
}

}  // namespace lnt
