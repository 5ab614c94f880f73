// Loading a run's trained networks, and writing its export: the ONNX models,
// export.json and the check rows.
#include "lnt/deploy/export.hpp"

#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/deploy/onnx_model.hpp"
#include "lnt/deploy/space_json.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/checkpoint_store.hpp"

namespace lnt {

namespace fs = std::filesystem;

namespace {

// The run's config with the agents' replay buffers at one transition: loading
// only the networks needs none. A config whose agents have no such keys is read as it is.
ExperimentConfig config_without_buffers(const fs::path& config_file, bool lnt_mode) {
  std::vector<std::string> overrides{"forward.buffer_size=1", "forward.learning_starts=0"};
  if (lnt_mode) overrides.insert(overrides.end(), {"reset.buffer_size=1", "reset.learning_starts=0"});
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

TrainedRun load_trained_run(const fs::path& folder) {
  const fs::path config_file = folder / "config.toml";
  if (!fs::exists(config_file)) throw UserError("'" + folder.string() + "' is not a run folder (no config.toml)");
  const fs::path checkpoints = checkpoint_dir(folder, CheckpointGeneration::latest);
  if (!fs::exists(checkpoints)) throw UserError("run folder '" + folder.string() + "' has no checkpoint (checkpoints/)");
  verify_checkpoint(checkpoints);
  TrainedRun run;
  run.config = load_config(config_file.string());
  run.config = config_without_buffers(config_file, run.config.lnt.mode == Mode::lnt);
  run.env = make_environment(run.config.env);
  run.forward = trained_agent(run.config.forward, *run.env, checkpoints / "forward.pt", "forward");
  if (run.config.lnt.mode == Mode::lnt)
    run.reset = trained_agent(run.config.reset, *run.env, checkpoints / "reset.pt", "reset");
  return run;
}

bool is_export_folder(const fs::path& path) { return fs::exists(path / "export.json"); }

namespace {

nlohmann::json action_json(const Space& space, const Action& action) {
  if (space.is_discrete()) return action.index;
  return action.values;
}

// Rows of observations and proposed actions (the forward policy's on even rows, random
// ones on odd rows, the env stepped with them), with lnt's own answers.
nlohmann::json check_rows(TrainedRun& run, const ExportOptions& options) {
  Environment& env = *run.env;
  const Space& actions = env.action_space();
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  Action forward_action = Action::for_space(actions), reset_action = forward_action, proposed = forward_action;
  std::vector<float> q(static_cast<size_t>(run.reset ? run.reset->ensemble_size() : 0));
  std::mt19937_64 rng(options.seed);
  nlohmann::json rows = nlohmann::json::array();
  const int64_t horizon = run.config.env.horizon;
  for (uint64_t episode = 0; static_cast<int64_t>(rows.size()) < options.check_rows; ++episode) {
    env.reset(options.seed + episode, obs);
    for (int64_t t = 0; t < horizon && static_cast<int64_t>(rows.size()) < options.check_rows; ++t) {
      nlohmann::json row{{"observation", obs}};
      run.forward->act(obs, /*explore=*/false, forward_action);
      row["forward_action"] = action_json(actions, forward_action);
      if (rows.size() % 2 == 0)
        proposed = forward_action;
      else
        random_action(actions, rng, proposed);
      row["proposed_action"] = action_json(actions, proposed);
      if (run.reset) {
        run.reset->act(obs, /*explore=*/false, reset_action);
        row["reset_action"] = action_json(actions, reset_action);
        run.reset->q_values(obs, proposed, q);
        row["q_values"] = q;
        row["abort"] = should_abort(run.config.lnt.abort_rule, q, run.config.lnt.q_min);
      }
      rows.push_back(std::move(row));
      const StepResult r = env.step(proposed, obs);
      if (r.failure || r.terminated) break;
    }
  }
  return rows;
}

void write_json(const fs::path& path, const nlohmann::json& value) {
  std::ofstream out(path, std::ios::trunc);
  out << value.dump(1) << "\n";
  out.close();
  if (!out) throw IoError("cannot write '" + path.string() + "'");
}

}  // namespace

std::vector<fs::path> export_run(const fs::path& run_folder, const fs::path& out, const ExportOptions& options) {
  TrainedRun run = load_trained_run(run_folder);
  std::error_code error;
  fs::create_directories(out, error);
  if (error) throw IoError("cannot create '" + out.string() + "': " + error.message());
  const std::string from = " of " + fs::absolute(run_folder).lexically_normal().string() + " (" +
                           run.config.env.name + ", lnt export)";
  std::vector<fs::path> files;
  nlohmann::json models;
  const AgentNetworks forward = *run.forward->networks();
  files.push_back(out / "forward_policy.onnx");
  write_policy_model(forward, files.back().string(), "the forward agent's deterministic policy" + from);
  models["forward_policy"] = files.back().filename().string();
  nlohmann::json description{{"format", "lnt export 1"},
                             {"run", fs::absolute(run_folder).lexically_normal().string()},
                             {"env", run.config.env.name},
                             {"mode", to_string(run.config.lnt.mode)},
                             {"forward_algo", run.config.forward.algo},
                             {"observation_space", space_json(forward.observation_space)},
                             {"action_space", space_json(forward.action_space)},
                             {"onnx_opset", kOnnxOpset}};
  if (run.reset) {
    const AgentNetworks reset = *run.reset->networks();
    files.push_back(out / "reset_policy.onnx");
    write_policy_model(reset, files.back().string(), "the reset agent's deterministic policy" + from);
    models["reset_policy"] = files.back().filename().string();
    files.push_back(out / "abort_test.onnx");
    write_abort_model(reset, run.config.lnt.abort_rule, run.config.lnt.q_min, files.back().string(),
                      "the early-abort test of the reset critics" + from);
    models["abort_test"] = files.back().filename().string();
    description["reset_algo"] = run.config.reset.algo;
    description["abort_test"] = {{"rule", to_string(run.config.lnt.abort_rule)},
                                 {"q_min", run.config.lnt.q_min},
                                 {"ensemble_size", reset.critics.members}};
  }
  description["models"] = models;
  description["check"] = "check.json";
  files.push_back(out / "check.json");
  write_json(files.back(), check_rows(run, options));
  files.push_back(out / "export.json");
  write_json(files.back(), description);
  return files;
}

}  // namespace lnt
