// The experiment config: plain structs with defaults and one line of doc per
// field, one struct per TOML section. Derived values (horizon, Q_min) are
// resolved from the final values, never stored as stale defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "lnt/agents/agent_factory.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

// [run]: budget, seeds, outputs.
struct RunConfig {
  std::string name;                    // Run folder name under output_dir; empty: "<env>-<mode>-seed<seed>".
  std::string output_dir = "runs";     // Parent folder of run folders.
  int64_t seed = 0;                    // Seed of everything random in the run.
  int64_t total_steps = 20000;         // Env steps to train for (both phases count).
  int64_t max_episodes = 0;            // Stop after this many forward episodes; 0: no limit.
  int64_t eval_every_steps = 1000;     // Deployed evaluation period in env steps; 0: only at the end.
  int64_t eval_episodes = 5;           // Episodes per deployed evaluation.
  int64_t checkpoint_every_steps = 0;  // Checkpoint period in env steps; 0: only at the end.
  double progress_every_seconds = 2.0; // Terminal progress line period.
};

// [lnt]: the protocol.
struct LntConfig {
  Mode mode = Mode::lnt;                        // lnt, status_quo or forward_only.
  double safety = 0.3;                          // p in (0, 1): Q_min = -(1 - p) * T unless q_min is set.
  std::optional<double> q_min;                  // Absolute Q_min; overrides safety when set.
  int64_t reset_attempts = 1;                   // N: failed reset phases in a row before a hard reset.
  AbortRule abort_rule = AbortRule::realistic;  // optimistic, realistic or pessimistic over K critics.
  bool share_experience = false;                // Each agent also learns from the other's steps, relabelled.
  bool parallel_updates = true;                 // With shared experience, update both agents on two threads.
  bool update_when_idle = false;                // The reset agent updates once after an episode without an env step.
  bool explore_in_reset = true;                 // The reset agent samples exploring actions in reset phases.
  bool abort_only_if_recoverable = false;       // No abort where the reset agent's own best action fails the rule too.
  bool hand_back = false;                       // After an abort, the forward agent takes over once its action passes.
  std::optional<double> terminal_reset_value;   // Q_reset of a terminal state; unset: staying at the lowest reset reward.
};

// The whole experiment.
struct ExperimentConfig {
  RunConfig run;
  EnvConfig env;
  LntConfig lnt;
  AgentConfig forward;  // [forward]: the forward agent.
  // [reset]: the reset agent (lnt mode only). Its critic is compared with
  // Q_min, so a SAC reset agent's critic leaves out the entropy bonus.
  AgentConfig reset = [] {
    AgentConfig a;
    a.sac.backup_entropy = false;
    return a;
  }();

  // T: env.horizon, or the environment's default.
  int64_t horizon() const;
  // Q_min: lnt.q_min, or -(1 - safety) * T.
  double q_min() const;
  // The reset agent's value of a terminal state: lnt.terminal_reset_value, or
  // gamma * r_low / (1 - gamma) with r_low the environment's lowest reset reward.
  double terminal_reset_value() const;
  // The run folder name: run.name or "<env>-<mode>-seed<seed>".
  std::string run_name() const;
  // The trainer settings with every derived value resolved.
  TrainerConfig trainer_config() const;
};

}  // namespace lnt
