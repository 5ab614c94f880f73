// Building a run's parts, and their checkpoints.
#include "lnt/run/session.hpp"

#include <fstream>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/agents/failure_critic.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/seeds.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"

namespace lnt {

Session::Session(const ExperimentConfig& c, const ForwardAgentFactory& forward_agent) : config(c) {
  resolve_config(config);
  trainer_config = config.trainer_config();
  trainer_config.forward_learns_reset_steps = !forward_agent;  // the caller's learns from its own steps
  env = make_environment(config.env);
  eval_env = make_environment(config.env);
  const int64_t seed = config.run.seed;
  forward = forward_agent ? forward_agent(*env)
                          : make_agent(config.forward, env->observation_space(), env->action_space(),
                                       derived_seed(seed, SeedUse::forward_agent), "forward");
  if (config.lnt.mode == Mode::lnt)
    reset = make_agent(config.reset, env->observation_space(), env->action_space(),
                       derived_seed(seed, SeedUse::reset_agent), "reset");
  if (config.failure.enabled)
    failure = std::make_unique<FailureCritic>(config.failure.critic, env->observation_space(), env->action_space(),
                                              derived_seed(seed, SeedUse::failure_critic));
  Agent* trainer_forward = forward.get();
  Agent* trainer_reset = reset.get();
  if (trainer_config.real_time_hz > 0.0) {  // the trainer acts with stand-ins; the learner thread updates the agents
    real_time = std::make_unique<RealTimeLearner>(*forward, reset.get(), env->observation_space().flat_size(),
                                                  env->action_space(), derived_seed(seed, SeedUse::acting_copies));
    trainer_forward = &real_time->forward();
    trainer_reset = real_time->reset();
    trainer_config.parallel_updates = false;  // the learner thread has the second core
  }
  trainer = std::make_unique<Trainer>(trainer_config, *env, *trainer_forward, trainer_reset,
                                      derived_seed(seed, SeedUse::trainer), failure.get());
  abort_map = std::make_unique<AbortMap>(*env);
  abort_map->attach(*trainer);
}

Session::~Session() = default;

namespace {

// A learner's save (an agent's, the failure critic's), any failure an IoError naming the file.
template <class Learner>
void save_agent(const Learner& agent, const std::filesystem::path& path) {
  try {
    agent.save(path.string());
  } catch (const IoError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();
    throw IoError("cannot write '" + path.string() + "': " + what.substr(0, what.find('\n')));
  }
}

// A learner's load, its failure a CheckpointError naming the file.
template <class Learner>
void load_agent(Learner& agent, const std::filesystem::path& path) {
  try {
    agent.load(path.string());
  } catch (const UserError&) {
    throw;
  } catch (const std::exception& e) {
    std::string what = e.what();
    throw CheckpointError("cannot read checkpoint file '" + path.string() + "': " + what.substr(0, what.find('\n')));
  }
}

// The env steps a checkpoint folder's trainer.json records, or -1.
int64_t checkpoint_steps(const std::filesystem::path& dir) {
  std::ifstream in(RunFolder::trainer_state(dir));
  const nlohmann::json state = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (state.is_discarded()) return -1;
  const nlohmann::json* steps = &state;
  for (const char* key : {"trainer", "counters", "env_steps"}) {
    if (!steps->is_object() || !steps->contains(key)) return -1;
    steps = &(*steps)[key];
  }
  return steps->is_number_integer() ? steps->get<int64_t>() : -1;
}

}  // namespace

void Session::save_checkpoint(const std::filesystem::path& folder, double wall_seconds) const {
  std::optional<RealTimeLearner::Hold> hold;  // the learner waits; its agents hold every step sent
  if (real_time) hold.emplace(*real_time);
  const std::filesystem::path staging = begin_checkpoint(folder);
  try {
    save_agent(*forward, staging / "forward.pt");
    if (reset) save_agent(*reset, staging / "reset.pt");
    if (failure) save_agent(*failure, staging / "failure.pt");
    const std::vector<double> env_state = env->save_state();
    nlohmann::json state{{"trainer", trainer->state()},
                         {"env_state", env_state.empty() ? nlohmann::json() : nlohmann::json(env_state)},
                         {"wall_seconds", wall_seconds}};
    if (abort_map->active()) state["aborts_by_cell"] = abort_map->state();
    if (!callback_state.is_null()) state["callbacks"] = callback_state;
    if (real_time) state["real_time_learner"] = real_time->state();
    write_file_atomically(RunFolder::trainer_state(staging), state.dump(1) + "\n");
    commit_checkpoint(folder);
  } catch (const IoError&) {
    abandon_checkpoint(folder);  // frees the space it took; the generations before are whole
    throw;
  }
}

double Session::load_checkpoint(const std::filesystem::path& folder, CheckpointGeneration generation) {
  const auto dir = checkpoint_dir(folder, generation);
  if (generation == CheckpointGeneration::latest && !std::filesystem::exists(dir) &&
      !std::filesystem::exists(checkpoint_dir(folder, CheckpointGeneration::previous)))
    throw UserError("run folder '" + folder.string() + "' has no checkpoint (checkpoints/)");
  try {
    if (!verify_checkpoint(dir))
      std::cerr << "warning: '" << dir.string()
                << "' has no manifest (an older lnt wrote it): its files are not verified\n";
  } catch (const CheckpointError& e) {
    if (generation == CheckpointGeneration::previous) throw;
    const auto previous = checkpoint_dir(folder, CheckpointGeneration::previous);
    std::string fallback;
    try {
      verify_checkpoint(previous);
      fallback = "; the previous checkpoint (step " + std::to_string(checkpoint_steps(previous)) +
                 ") is intact: lnt train --resume " + folder.string() + " --resume-previous continues from it";
    } catch (const CheckpointError& p) {
      fallback = "; there is no intact previous checkpoint either (" + std::string(p.what()) + ")";
    }
    throw CheckpointError(std::string(e.what()) + fallback);
  }
  std::ifstream in(RunFolder::trainer_state(dir));
  const nlohmann::json state = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (state.is_discarded() || !state.contains("trainer"))
    throw CheckpointError("'" + RunFolder::trainer_state(dir).string() + "' is not a checkpoint lnt wrote");
  if (state["env_state"].is_null())
    throw UserError("environment '" + config.env.name +
                    "' does not save its state (Environment::save_state), so this run cannot be resumed");
  std::optional<RealTimeLearner::Hold> hold;
  if (real_time) hold.emplace(*real_time);
  load_agent(*forward, dir / "forward.pt");
  if (reset) load_agent(*reset, dir / "reset.pt");
  if (real_time) real_time->publish_all();
  if (failure) load_agent(*failure, dir / "failure.pt");
  trainer->load_state(state["trainer"]);
  abort_map->load_state(state);
  env->load_state(state["env_state"].get<std::vector<double>>());
  if (real_time && state.contains("real_time_learner")) real_time->load_state(state["real_time_learner"]);
  callback_state = state.contains("callbacks") ? state["callbacks"] : nlohmann::json();
  return state.value("wall_seconds", 0.0);
}

}  // namespace lnt
