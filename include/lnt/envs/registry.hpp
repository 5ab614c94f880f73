// The registry of environments by name: the single source of names, with
// dimensions, tags and default horizons. `lnt envs` prints it. Each built-in
// task declares its EnvSpec beside its own code; a user's own environment
// joins with EnvRegistry::global().add(...).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lnt/core/environment.hpp"
#include "lnt/core/fields.hpp"
#include "lnt/core/registry.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

// Settings of the [env] section.
struct EnvConfig {
  std::string name = "gridworld-4x4";
  std::string python;  // An environment written in Python, by import path (envs/python_envs.hpp).
  int64_t horizon = 0;
  std::vector<std::string> map;
  std::string reset_reward;
  bool terminate_on_fall = false;
  // The environment's own parameters (EnvSpec::parameters), as [env] gives them: env.drop_at = 2.0.
  // A parameter the config does not set is absent here and takes its declared default.
  std::map<std::string, double> parameters;

  // The config of environment `name`, every other field at its default.
  static EnvConfig named(std::string name) {
    EnvConfig config;
    config.name = std::move(name);
    return config;
  }

  // The value of the environment's parameter `key`: the config's, else the one its spec declares.
  // Throws std::invalid_argument when the environment declares no such parameter.
  double parameter(const std::string& key) const;

  void fields(FieldVisitor& v) {
    v.string("name", name, false, "Registered environment name (lnt envs lists them).");
    v.string("python", python, true,
             "An environment written in Python, by import path: \"package.module:Factory\" (then also its "
             "name); its keyword arguments are keys of [env]. Empty: none.");
    v.integer("horizon", horizon, {0, 1000000},
              "T: most steps of a forward and of a reset phase; 0: the environment's default.");
    v.string_list("map", map, "Gridworlds only: rows of S/F/H/G/A replacing the default map.");
    v.string("reset_reward", reset_reward, true,
             "Environments with several reset rewards: which one; empty: the first.");
    v.boolean("terminate_on_fall", terminate_on_fall,
              "Tasks tagged 'fall-ends-episode' (hopper): a fall is a terminal state, as in plain RL (Gymnasium); "
              "false: the body lies where it fell and the phase goes on, as in the paper's code.");
  }
};

// A parameter an environment declares: a key of [env] of its own, read, checked, documented and
// swept (--grid env.KEY=...) like every other key. Its value reaches `make` through
// EnvConfig::parameter.
struct EnvParameter {
  enum class Type { number, integer, boolean };
  std::string name;    // The key in [env]; not one of [env]'s own keys.
  double value = 0.0;  // Its default (0 or 1 for a boolean).
  Type type = Type::number;
  RealRange range;  // For numbers and integers.
  std::string doc;  // One line, for `lnt envs` and messages.
};

// One reset reward an environment offers.
struct ResetRewardSpec {
  std::string name;          // The value of env.reset_reward; empty for an environment's only one.
  double lowest = -1.0;      // Documented lowest reset reward per step.
  double done_above = -0.3;  // reset_done implies a reset reward above this.
};

// One registered environment.
struct EnvSpec {
  std::string name;               // Unique name used in configs.
  std::string description;        // One line for `lnt envs`.
  std::vector<std::string> tags;  // E.g. "gridworld", "discrete".
  int64_t default_horizon = 100;  // T when the config does not set it.
  double reward_low = -1e300;     // Documented range of the forward reward per step.
  double reward_high = 1e300;
  // Whether a first step of the idle action (zeros; index 0 for discrete
  // actions) from reset() stays in the reset set, at a reset reward no lower
  // than any state outside the reset set earns (check_environment tests both).
  bool starts_in_reset_set = true;
  // Whether StepResult::success means something on this task (the hopper's has no goal to reach): an
  // end-of-run line gives the success rate only where it does.
  bool defines_success = true;
  // The reset rewards it offers, the default first: one unnamed one unless it has several.
  std::vector<ResetRewardSpec> reset_rewards{ResetRewardSpec{}};
  // Drives a fresh instance into its irreversible state (a fall off the cliff,
  // say) and returns the last step; empty when the task has no irreversible state.
  std::function<StepResult(Environment&)> scripted_fall;
  // Drives a fresh instance into a state where the forward task is achieved
  // (the peg inserted, the cheetah running at 10 m/s far from the start) and
  // returns that step; empty when none is scripted. That state must not be in
  // the reset set, and must pay more forward reward than idling at the start.
  std::function<StepResult(Environment&)> scripted_goal;
  // Its own keys of [env], with their defaults and ranges.
  std::vector<EnvParameter> parameters;
  // Checks the task's own settings in [env] (a gridworld's map, say); throws
  // ConfigError. Empty: env.map must not be given.
  std::function<void(const EnvConfig&)> check_config;
  std::function<std::unique_ptr<Environment>(const EnvConfig&)> make;  // Builds an instance.
  // Draws an instance that `make` built, width x height pixels; empty: it cannot be drawn.
  std::function<std::unique_ptr<View>(Environment&, int width, int height)> view;

  bool has_tag(const std::string& tag) const;
  // The reset reward env.reset_reward names (empty: the default); throws ConfigError if it has none of that name.
  const ResetRewardSpec& reset_reward(const std::string& name) const;
  // The lowest reset reward per step of the named reset reward (empty: the default).
  double lowest_reset_reward(const std::string& name) const { return reset_reward(name).lowest; }
  // The parameter of that name; nullptr if it declares none.
  const EnvParameter* parameter(const std::string& name) const;
};

class EnvRegistry : public Registry<EnvSpec> {
 public:
  EnvRegistry() : Registry("environment", "env.name") {}
  // The process-wide registry, with the built-in environments.
  static EnvRegistry& global();
  // Register an environment; throws std::invalid_argument on a duplicate name, no factory, no reset
  // reward, or a parameter named as one of [env]'s own keys, twice, or with its default out of range.
  void add(EnvSpec spec);
};

// The one check of an [env] section: a registered name, a reset reward it
// offers, settings its check_config accepts. Returns the spec; throws ConfigError.
const EnvSpec& check_env_config(const EnvConfig& config);

// Build the environment a config names, after check_env_config.
std::unique_ptr<Environment> make_environment(const EnvConfig& config);

}  // namespace lnt
