// The registry of environments by name: the single source of names, with
// dimensions, tags and default horizons. `lnt envs` prints it. A user's own
// environment joins it with EnvRegistry::global().add(...).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "lnt/core/environment.hpp"

namespace lnt {

// Settings of the [env] section.
struct EnvConfig {
  std::string name = "gridworld-4x4";  // Registered environment name.
  int64_t horizon = 0;                 // T; 0 means the environment's default.
  std::vector<std::string> map;        // Gridworlds only: rows of S/F/H/G/A replacing the default map.
  std::string reset_reward;            // Environments with several: which reset reward; empty: the first.
};

// One registered environment.
struct EnvSpec {
  std::string name;                  // Unique name used in configs.
  std::string description;           // One line for `lnt envs`.
  std::vector<std::string> tags;     // E.g. "gridworld", "discrete".
  int64_t default_horizon = 100;     // T when the config does not set it.
  bool accepts_map = false;          // Whether env.map may be given.
  double reward_low = -1e300;        // Documented range of the forward reward per step.
  double reward_high = 1e300;
  bool starts_in_reset_set = true;   // Whether reset() places the system where the reset reward is best.
  // Drives a fresh instance into its irreversible state (a fall off the cliff,
  // say) and returns the last step; empty when the task has no irreversible state.
  std::function<StepResult(Environment&)> scripted_fall;
  std::vector<std::string> reset_rewards;  // Names env.reset_reward may take (first: the default); empty: one only.
  double reset_done_above = -0.3;          // reset_done implies a reset reward above this.
  double reset_reward_low = -1.0;          // Documented lowest reset reward per step (of the only one).
  std::vector<double> reset_reward_lows;   // With several: the lowest of each entry of reset_rewards.
  std::function<std::unique_ptr<Environment>(const EnvConfig&)> make;  // Builds an instance.

  bool has_tag(const std::string& tag) const;
  // The lowest reset reward per step of the named reset reward (empty: the default).
  double lowest_reset_reward(const std::string& reset_reward) const;
};

class EnvRegistry {
 public:
  // The process-wide registry, with the built-in environments.
  static EnvRegistry& global();

  // Register an environment; throws std::invalid_argument on a duplicate name.
  void add(EnvSpec spec);
  // The spec of `name`, or nullptr.
  const EnvSpec* find(const std::string& name) const;
  // The spec of `name`; throws ConfigError listing the registered names.
  const EnvSpec& get(const std::string& name) const;
  // All specs in registration order.
  const std::vector<EnvSpec>& all() const { return specs_; }
  // Comma-separated names, for messages.
  std::string names() const;

 private:
  std::vector<EnvSpec> specs_;
};

// Check env.reset_reward against what the environment offers; throws ConfigError.
void validate_reset_reward(const EnvSpec& spec, const std::string& reset_reward);

// Build the environment a config names; throws ConfigError for an unknown name or a bad map.
std::unique_ptr<Environment> make_environment(const EnvConfig& config);

}  // namespace lnt
