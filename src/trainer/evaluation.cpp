// Deployed evaluation of the forward policy, or of any fixed policy.
#include "lnt/trainer/evaluation.hpp"

#include <exception>
#include <string>
#include <vector>

#include "lnt/core/error.hpp"
#include "lnt/core/step_guard.hpp"

namespace lnt {

namespace {

// "deployed evaluation, episode 2, step 14"
std::string evaluation_step_context(int64_t episode, int64_t step) {
  return "deployed evaluation, episode " + std::to_string(episode + 1) + ", step " + std::to_string(step + 1);
}

}  // namespace

EvalResult evaluate(Environment& env, const PolicyFunction& policy, int64_t horizon, int64_t episodes, uint64_t seed,
                    std::vector<double>* returns) {
  EvalResult out;
  out.episodes = episodes;
  if (returns) returns->clear();
  if (episodes <= 0) return out;
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  Action action = Action::for_space(env.action_space());
  for (int64_t e = 0; e < episodes; ++e) {
    env.reset(seed + static_cast<uint64_t>(e), obs);
    double ret = 0.0;
    bool success = false, irreversible = false;
    for (int64_t t = 0; t < horizon; ++t) {
      policy(obs, action);
      StepResult r;
      try {
        r = env.step(action, obs);
      } catch (const std::exception& ex) {
        std::throw_with_nested(EnvironmentError(evaluation_step_context(e, t) + ": step() threw: " + ex.what()));
      }
      if (r.failure) break;  // the episode ends where the simulation did
      if (const std::optional<NonFiniteValue> bad = non_finite_value(r, obs))
        throw EnvironmentError(evaluation_step_context(e, t) + ": step() returned " + bad->describe());
      ret += r.reward;
      success = success || r.success;
      irreversible = irreversible || r.irreversible;
      if (r.terminated) break;
    }
    if (returns) returns->push_back(ret);
    out.mean_return += ret;
    out.success_rate += success ? 1.0 : 0.0;
    out.irreversible_rate += irreversible ? 1.0 : 0.0;
  }
  out.mean_return /= static_cast<double>(episodes);
  out.success_rate /= static_cast<double>(episodes);
  out.irreversible_rate /= static_cast<double>(episodes);
  return out;
}

EvalResult evaluate(Environment& env, Agent& agent, int64_t horizon, int64_t episodes, uint64_t seed) {
  return evaluate(
      env, [&agent](std::span<const float> obs, Action& action) { agent.act(obs, /*explore=*/false, action); }, horizon,
      episodes, seed);
}

}  // namespace lnt
