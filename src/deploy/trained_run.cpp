// Loading a run's trained networks alone, and reading an export folder's description.
#include "lnt/deploy/trained_run.hpp"

#include <fstream>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/deploy/onnx_model.hpp"
#include "lnt/deploy/space_json.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {

namespace fs = std::filesystem;

namespace {

// The run's config with the agents' replay buffers at one transition: loading
// only the networks needs none. A config whose agents have no such keys is read as it is.
ExperimentConfig config_without_buffers(const fs::path& config_file) {
  const std::vector<std::string> overrides{"forward.buffer_size=1", "forward.learning_starts=0",
                                           "reset.buffer_size=1", "reset.learning_starts=0"};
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
  bool loaded = false;
  try {
    loaded = agent->load_networks(file.string());
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw UserError("cannot read the networks of '" + file.string() + "': " + what.substr(0, what.find('\n')));
  }
  if (!loaded || !agent->networks())
    throw UserError("algorithm '" + config.algo + "' of the " + role +
                    " agent does not give its networks (Agent::networks and Agent::load_networks)");
  return agent;
}

}  // namespace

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

bool is_export_folder(const fs::path& path) { return ExportFolder(path).holds_export(); }

nlohmann::json read_export_description(const fs::path& folder) {
  std::ifstream in(ExportFolder(folder).manifest());
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const nlohmann::json* format = json.is_object() && json.contains("format") ? &json["format"] : nullptr;
  if (!format || *format != "lnt export 1")
    throw UserError("'" + ExportFolder(folder).manifest().string() + "' is not an export lnt wrote");
  return json;
}

AgentNetworks exported_networks(const fs::path& folder, const nlohmann::json& description, const std::string& model) {
  const std::string file = ExportFolder(folder).manifest().string();
  try {
    if (!description.contains("models") || !description["models"].contains(model))
      throw UserError("the export '" + folder.string() + "' has no " + model + " model" +
                      (model == "forward_policy" ? "" : " (only a Leave No Trace run has a reset agent)"));
    AgentNetworks n;
    n.observation_space = space_from_json(description.at("observation_space"));
    n.action_space = space_from_json(description.at("action_space"));
    DenseEnsemble& slot = model == "abort_test" ? n.critics : n.policy;
    slot = read_model_network((folder / description["models"][model].get<std::string>()).string());
    n.check();
    return n;
  } catch (const nlohmann::json::exception& e) {
    throw UserError("'" + file + "' is damaged: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw UserError("the export '" + folder.string() + "': " + e.what());
  }
}

}  // namespace lnt
