// Derived values of the experiment config, resolved once.
#include "lnt/config/config.hpp"

#include <cmath>

#include "lnt/core/error.hpp"

namespace lnt {

TrainerConfig ExperimentConfig::trainer_config() const {
  TrainerConfig t;
  static_cast<LntConfig&>(t) = lnt;
  t.horizon = env.horizon;
  t.reset_discount = discount(reset);
  t.non_finite = run.non_finite;
  t.failure = failure.abort;
  return t;
}

double discounted_q_min(double safety, int64_t horizon, double gamma, double lowest_reset_reward) {
  // Q of a state k = (1 - p) T steps from the reset set, each at the lowest reset reward
  const double steps = (1.0 - safety) * static_cast<double>(horizon);
  return lowest_reset_reward * (1.0 - std::pow(gamma, steps)) / (1.0 - gamma);
}

double value_fraction_q_min(double safety, int64_t horizon, double gamma, double lowest_reset_reward) {
  const double lowest_phase_value =
      lowest_reset_reward * (1.0 - std::pow(gamma, static_cast<double>(horizon))) / (1.0 - gamma);
  return (1.0 - safety) * lowest_phase_value;
}

void resolve_config(ExperimentConfig& c) {
  // the rules across keys hold for a resolved config too: code may have edited it since
  const EnvSpec& spec = check_env_config(c.env);
  if (c.failure.enabled && c.lnt.mode != Mode::lnt)
    throw ConfigError(
        "failure.enabled: the failure critic vetoes forward actions, which only lnt.mode = \"lnt\" "
        "does (this config has lnt.mode = \"" +
        to_string(c.lnt.mode) + "\")");
  if (c.failure.enabled && c.lnt.real_time_hz > 0.0)
    throw ConfigError(
        "lnt.real_time_hz: the real-time loop does not run the failure critic yet (its veto learns from every "
        "step on the actor's thread); set failure.enabled = false or lnt.real_time_hz = 0");
  if (c.resolved) return;
  if (c.env.horizon == 0) c.env.horizon = spec.default_horizon;
  for (const EnvParameter& p : spec.parameters) c.env.parameters.emplace(p.name, p.value);  // the defaults
  if (c.env.reset_reward.empty() && !spec.reset_rewards.empty()) c.env.reset_reward = spec.reset_rewards.front().name;
  if (!is_set(c.lnt.q_min))
    c.lnt.q_min = c.lnt.protocol == Protocol::paper ? discounted_q_min(c.lnt.safety, c.env.horizon, discount(c.reset),
                                                                       spec.lowest_reset_reward(c.env.reset_reward))
                                                    : -(1.0 - c.lnt.safety) * static_cast<double>(c.env.horizon);
  if (!is_set(c.lnt.terminal_reset_value)) {
    const double gamma = discount(c.reset);
    c.lnt.terminal_reset_value = gamma * spec.lowest_reset_reward(c.env.reset_reward) / (1.0 - gamma);
  }
  if (c.run.name.empty()) c.run.name = c.env.name + "-" + to_string(c.lnt.mode) + "-seed" + std::to_string(c.run.seed);
  c.resolved = true;
}

}  // namespace lnt
