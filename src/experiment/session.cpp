// Building a run's parts, and their checkpoints.
#include "lnt/experiment/session.hpp"

#include <fstream>

#include <nlohmann/json.hpp>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/experiment/run_folder.hpp"

namespace lnt {

Session::Session(const ExperimentConfig& c) : config(c) {
  resolve_config(config);
  trainer_config = config.trainer_config();
  env = make_environment(config.env);
  eval_env = make_environment(config.env);
  const auto seed = static_cast<uint64_t>(config.run.seed);
  forward = make_agent(config.forward, env->observation_space(), env->action_space(), seed * 1000 + 1, "forward");
  if (config.lnt.mode == Mode::lnt)
    reset = make_agent(config.reset, env->observation_space(), env->action_space(), seed * 1000 + 2, "reset");
  trainer = std::make_unique<Trainer>(trainer_config, *env, *forward, reset.get(), seed * 1000 + 3);
  abort_map = std::make_unique<AbortMap>(*env);
  abort_map->attach(*trainer);
}

void Session::save_checkpoint(const std::filesystem::path& folder, double wall_seconds) const {
  namespace fs = std::filesystem;
  const fs::path dir = folder / "checkpoints", fresh = folder / "checkpoints.tmp", old = folder / "checkpoints.old";
  fs::remove_all(fresh);
  fs::create_directories(fresh);
  forward->save((fresh / "forward.pt").string());
  if (reset) reset->save((fresh / "reset.pt").string());
  const std::vector<double> env_state = env->save_state();
  nlohmann::json state{{"trainer", trainer->state()},
                       {"env_state", env_state.empty() ? nlohmann::json() : nlohmann::json(env_state)},
                       {"wall_seconds", wall_seconds}};
  if (abort_map->active()) state["aborts_by_cell"] = abort_map->state();
  write_file_atomically(fresh / "trainer.json", state.dump(1) + "\n");
  fs::remove_all(old);
  if (fs::exists(dir)) fs::rename(dir, old);
  fs::rename(fresh, dir);
  fs::remove_all(old);
}

double Session::load_checkpoint(const std::filesystem::path& folder) {
  const auto dir = folder / "checkpoints";
  std::ifstream in(dir / "trainer.json");
  if (!in) throw UserError("run folder '" + folder.string() + "' has no checkpoint (checkpoints/trainer.json)");
  const nlohmann::json state = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (state.is_discarded() || !state.contains("trainer"))
    throw UserError("'" + (dir / "trainer.json").string() + "' is not a checkpoint lnt wrote");
  if (state["env_state"].is_null())
    throw UserError("environment '" + config.env.name +
                    "' does not save its state (Environment::save_state), so this run cannot be resumed");
  forward->load((dir / "forward.pt").string());
  if (reset) reset->load((dir / "reset.pt").string());
  trainer->load_state(state["trainer"]);
  abort_map->load_state(state);
  env->load_state(state["env_state"].get<std::vector<double>>());
  return state.value("wall_seconds", 0.0);
}

}  // namespace lnt
