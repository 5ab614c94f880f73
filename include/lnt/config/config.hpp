// The experiment config: one struct per TOML section, each with its field
// list (core/fields.hpp). Derived values (T, Q_min, the terminal reset
// value, the run name) are resolved once, after the overrides, by
// resolve_config: a resolved config holds every value the run uses.
#pragma once

#include <cstdint>
#include <string>

#include "lnt/agents/agent_registry.hpp"
#include "lnt/agents/failure_critic_config.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/step_guard.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

// [run]: budget, seeds, outputs.
struct RunConfig {
  std::string name;
  std::string output_dir = "runs";
  int64_t seed = 0;
  int64_t total_steps = 20000;
  int64_t max_episodes = 0;
  int64_t eval_every_steps = 1000;
  int64_t eval_episodes = 5;
  int64_t eval_last_k = 5;
  int64_t checkpoint_every_steps = 0;
  double progress_every_seconds = 2.0;
  NonFinitePolicy non_finite = NonFinitePolicy::stop;
  bool check_env = true;

  void fields(FieldVisitor& v) {
    v.string("name", name, true,
             "Run folder name under output_dir; empty: \"<config file stem>-seed<seed>\", as lnt sweep names "
             "it (\"<env>-<mode>-seed<seed>\" for a config not read from a file).");
    v.require(name.find('/') == std::string::npos, "name", "must not contain '/'");
    v.require(name != "." && name != "..", "name", "must name a folder, not '" + name + "'");
    v.string("output_dir", output_dir, false, "Parent folder of run folders.");
    v.integer("seed", seed, {0}, "Seed of everything random in the run.");
    v.integer("total_steps", total_steps, {1}, "Env steps to train for (both phases count).");
    v.integer("max_episodes", max_episodes, {0}, "Stop after this many forward episodes; 0: no limit.");
    v.integer("eval_every_steps", eval_every_steps, {0},
              "Deployed evaluation period in env steps; 0: only at the end.");
    v.integer("eval_episodes", eval_episodes, {1, 100000}, "Episodes per deployed evaluation.");
    v.integer("eval_last_k", eval_last_k, {1, 100000},
              "Summaries and tables also give the mean of the last K deployed evaluations, the final one included.");
    v.integer("checkpoint_every_steps", checkpoint_every_steps, {0},
              "Checkpoint period in env steps; 0: only at the end.");
    v.number("progress_every_seconds", progress_every_seconds, {0.0, 1e6, true}, "Terminal progress line period.");
    v.choice("non_finite", non_finite, kNonFinitePolicies,
             "A step whose observation, reward or reset reward is not finite: stop (the run ends, failed, naming "
             "the field, its index and the env step) or simulation_failure (counted, logged, a hard reset).");
    v.boolean("check_env", check_env,
              "Before training, a short conformance check of the environment (lnt check-env's, 1,000 steps).");
  }
};

// [failure]: the failure critic (agents/failure_critic.hpp) and its veto of
// forward actions, next to the reset critics' (lnt mode only; off by default).
struct FailureConfig {
  bool enabled = false;
  FailureAbortConfig abort;    // epsilon, abort_rule, abort_starts: when it vetoes.
  FailureCriticConfig critic;  // gamma, K, networks, buffers: how it learns.

  void fields(FieldVisitor& v) {
    v.boolean("enabled", enabled,
              "Learn a failure critic from StepResult::cost and let it veto forward actions too (lnt mode).");
    abort.fields(v);
    critic.fields(v);
  }
};

// The whole experiment.
struct ExperimentConfig {
  RunConfig run;
  EnvConfig env;
  LntConfig lnt;
  AgentConfig forward = AgentConfig::defaults(AgentRole::forward);  // [forward]: the forward agent.
  // [reset]: the reset agent (lnt mode only). Its critic is compared with Q_min.
  AgentConfig reset = AgentConfig::defaults(AgentRole::reset);
  FailureConfig failure;  // [failure]: off unless enabled.
  bool resolved = false;  // Set by resolve_config, which leaves a resolved config as it is.

  // The trainer's settings: [lnt] and T (of a resolved config).
  TrainerConfig trainer_config() const;
  // Resolved values, by name (of a resolved config, such as load_config returns).
  int64_t horizon() const { return env.horizon; }
  double q_min() const { return lnt.q_min; }
  double terminal_reset_value() const { return lnt.terminal_reset_value; }
  const std::string& run_name() const { return run.name; }
};

// The paper protocol's Q_min: the reset critics' discounted value of a state
// (1 - safety) T steps from the reset set, each step at `lowest_reset_reward`:
// r_low (1 - gamma^((1 - p) T)) / (1 - gamma), inside the Q range
// [r_low / (1 - gamma), 0] whatever T is (-97.0 at p 0.3, T 500, gamma 0.99, r_low -1).
double discounted_q_min(double safety, int64_t horizon, double gamma, double lowest_reset_reward);

// lnt's rule for Q_min, which the bundled LNT configs follow (a test holds them to it): the fraction
// 1 - safety of the lowest value a reset phase of T steps can have, r_low (1 - gamma^T) / (1 - gamma):
// the paper's -(1 - p) T read in the critic's units (-69.5 at p 0.3, T 500, gamma 0.99, r_low -1;
// docs/results.md, "The safety threshold on the locomotion tasks").
double value_fraction_q_min(double safety, int64_t horizon, double gamma, double lowest_reset_reward);

// Fill in every derived value: env.horizon (0: the environment's default),
// env.reset_reward (empty: its first), lnt.q_min (unset: -(1 - safety) T, or
// discounted_q_min under lnt.protocol = "paper"),
// lnt.terminal_reset_value (unset: gamma r_low / (1 - gamma) of the reset
// agent) and run.name (empty: "<env>-<mode>-seed<seed>"). Validates the
// environment settings against the registry, and that an enabled [failure]
// runs in lnt mode; throws ConfigError. A resolved config (load_config's,
// say) is validated again, since code may have edited it, but its values are
// derived once.
void resolve_config(ExperimentConfig& config);

}  // namespace lnt
