// Derived values of the experiment config.
#include "lnt/config/config.hpp"

namespace lnt {

int64_t ExperimentConfig::horizon() const {
  return env.horizon > 0 ? env.horizon : EnvRegistry::global().get(env.name).default_horizon;
}

double ExperimentConfig::q_min() const {
  return lnt.q_min ? *lnt.q_min : -(1.0 - lnt.safety) * static_cast<double>(horizon());
}

double ExperimentConfig::terminal_reset_value() const {
  if (lnt.terminal_reset_value) return *lnt.terminal_reset_value;
  const double gamma = discount(reset);
  return gamma * EnvRegistry::global().get(env.name).lowest_reset_reward(env.reset_reward) / (1.0 - gamma);
}

std::string ExperimentConfig::run_name() const {
  if (!run.name.empty()) return run.name;
  return env.name + "-" + to_string(lnt.mode) + "-seed" + std::to_string(run.seed);
}

TrainerConfig ExperimentConfig::trainer_config() const {
  TrainerConfig t;
  t.mode = lnt.mode;
  t.horizon = horizon();
  t.q_min = q_min();
  t.reset_attempts = lnt.reset_attempts;
  t.abort_rule = lnt.abort_rule;
  t.share_experience = lnt.share_experience;
  t.parallel_updates = lnt.parallel_updates;
  t.update_when_idle = lnt.update_when_idle;
  t.explore_in_reset = lnt.explore_in_reset;
  t.abort_only_if_recoverable = lnt.abort_only_if_recoverable;
  t.hand_back = lnt.hand_back;
  t.terminal_reset_value = terminal_reset_value();
  return t;
}

}  // namespace lnt
