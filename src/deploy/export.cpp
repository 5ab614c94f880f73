// Writing a run's export: the ONNX models, export.json and the check rows.
#include "lnt/deploy/export.hpp"

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "lnt/core/error.hpp"
#include "lnt/deploy/onnx_model.hpp"
#include "lnt/deploy/space_json.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/trained_run.hpp"

namespace lnt {

namespace fs = std::filesystem;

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
  CriticValues* critics = run.reset ? facet<CriticValues>(*run.reset) : nullptr;
  if (run.reset && !critics) throw UserError("the run's reset agent gives no critic values (CriticValues)");
  std::vector<float> q(static_cast<size_t>(critics ? critics->ensemble_size() : 0));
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
        critics->q_values(obs, proposed, q);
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

}  // namespace

std::vector<fs::path> export_run(const fs::path& run_folder, const fs::path& out, const ExportOptions& options) {
  TrainedRun run = load_trained_run(run_folder);
  std::error_code error;
  fs::create_directories(out, error);
  if (error) throw IoError("cannot create '" + out.string() + "': " + error.message());
  const std::string from =
      " of " + fs::absolute(run_folder).lexically_normal().string() + " (" + run.config.env.name + ", lnt export)";
  std::vector<fs::path> files;
  nlohmann::json models;
  const AgentNetworks forward = networks_of(*run.forward);
  files.push_back(ExportFolder(out).forward_policy());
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
    const AgentNetworks reset = networks_of(*run.reset);
    files.push_back(ExportFolder(out).reset_policy());
    write_policy_model(reset, files.back().string(), "the reset agent's deterministic policy" + from);
    models["reset_policy"] = files.back().filename().string();
    files.push_back(ExportFolder(out).abort_test());
    write_abort_model(reset, run.config.lnt.abort_rule, run.config.lnt.q_min, files.back().string(),
                      "the early-abort test of the reset critics" + from);
    models["abort_test"] = files.back().filename().string();
    description["reset_algo"] = run.config.reset.algo;
    description["abort_test"] = {{"rule", to_string(run.config.lnt.abort_rule)},
                                 {"q_min", run.config.lnt.q_min},
                                 {"ensemble_size", reset.critics.members}};
  }
  if (run.config.failure.enabled)  // in training it vetoes too; the exported test is the reset critics' alone
    description["failure_critic"] = "not exported: in training this run's failure critic vetoed forward actions too";
  description["models"] = models;
  files.push_back(ExportFolder(out).check());
  description["check"] = files.back().filename().string();
  write_file_atomically(files.back(), check_rows(run, options).dump(1) + "\n");
  files.push_back(ExportFolder(out).manifest());
  write_file_atomically(files.back(), description.dump(1) + "\n");
  return files;
}

}  // namespace lnt
