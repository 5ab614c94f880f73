// Idle and random baselines of a task.
#include "lnt/run/baseline.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lnt/core/error.hpp"

namespace lnt {

const char* to_string(BaselinePolicy policy) { return policy == BaselinePolicy::idle ? "idle" : "random"; }

namespace {

void idle_action(std::span<const float>, Action& action) {
  action.index = 0;
  std::fill(action.values.begin(), action.values.end(), 0.0f);
}

}  // namespace

EvalResult idle_evaluation(Environment& env, int64_t horizon, int64_t episodes, uint64_t seed) {
  return evaluate(env, idle_action, horizon, episodes, seed);
}

BaselineReturn baseline_return(const EnvConfig& config, BaselinePolicy policy, int64_t episodes, uint64_t seed) {
  const EnvSpec& spec = check_env_config(config);
  const std::unique_ptr<Environment> env = spec.make(config);
  const int64_t horizon = config.horizon > 0 ? config.horizon : spec.default_horizon;
  const Space& space = env->action_space();
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  PolicyFunction act = idle_action;
  if (policy == BaselinePolicy::random && !space.is_discrete())
    for (size_t i = 0; i < space.low.size(); ++i)
      if (!std::isfinite(space.low[i]) || !std::isfinite(space.high[i]))
        throw UserError("the random baseline of '" + config.name + "' needs a bounded action box");
  if (policy == BaselinePolicy::random)
    act = [&](std::span<const float>, Action& action) { random_action(space, rng, action); };
  BaselineReturn out;
  out.policy = policy;
  out.horizon = horizon;
  std::vector<double> returns;
  out.eval = evaluate(*env, act, horizon, episodes, seed, &returns);
  BootstrapOptions options;
  options.seed = seed;
  out.mean_return = bootstrap(returns, mean_of, options);
  return out;
}

}  // namespace lnt
