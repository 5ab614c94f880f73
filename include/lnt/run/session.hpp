// Everything one run holds: its resolved config, the environment and the
// evaluation environment, the agents (and the failure critic, if enabled),
// the trainer and the abort map, built
// from the config before a run folder is touched (so bad input leaves no
// trace), and the checkpoints of all of it. `lnt train` and `lnt bench
// --loop` run the same session.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>

#include "lnt/config/config.hpp"
#include "lnt/core/agent.hpp"
#include "lnt/core/environment.hpp"
#include "lnt/run/abort_map.hpp"
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/trainer/real_time_learner.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

class FailureCritic;  // lnt/agents/failure_critic.hpp (LibTorch): a Session holds one, its users need not

struct Session {
  ExperimentConfig config;  // Resolved.
  TrainerConfig trainer_config;
  std::unique_ptr<Environment> env, eval_env;
  std::unique_ptr<Agent> forward, reset;   // reset: lnt mode only.
  std::unique_ptr<FailureCritic> failure;  // With [failure] enabled only.
  // The real-time loop's learner thread (lnt.real_time_hz > 0): the trainer holds its stand-ins.
  std::unique_ptr<RealTimeLearner> real_time;
  std::unique_ptr<Trainer> trainer;
  std::unique_ptr<AbortMap> abort_map;
  // The run's callbacks' states (run/callbacks.hpp), kept in each checkpoint and read back by
  // load_checkpoint (null: none).
  nlohmann::json callback_state;

  // The caller's forward agent, made for the session's environment (RunOptions::forward_agent).
  using ForwardAgentFactory = std::function<std::unique_ptr<Agent>(const Environment& env)>;

  // Build it all; throws ConfigError for a config the environment or agents reject. With
  // `forward_agent`, the forward agent is the one it makes, not the config's [agent].
  explicit Session(const ExperimentConfig& config, const ForwardAgentFactory& forward_agent = {});
  ~Session();  // Where FailureCritic is complete.

  // The forward agent the trainer acts with: `forward`, or in the real-time loop its stand-in
  // (what evaluations and callbacks may use while the learner thread updates `forward`).
  Agent& acting_forward() const { return real_time ? real_time->forward() : *forward; }

  // Write a new checkpoint generation of `folder` (checkpoint_store.hpp).
  // Throws IoError naming the file that could not be written; the generations
  // already there are untouched then.
  void save_checkpoint(const std::filesystem::path& folder, double wall_seconds) const;
  // Restore a checkpoint generation of `folder`, verified against its
  // manifest; returns the wall seconds the run had used. Throws
  // CheckpointError naming a damaged file (and, for the latest, whether the
  // previous generation can be resumed instead), UserError when the
  // environment cannot restore its state.
  double load_checkpoint(const std::filesystem::path& folder,
                         CheckpointGeneration generation = CheckpointGeneration::latest);
};

}  // namespace lnt
