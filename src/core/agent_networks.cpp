// Evaluating an agent's networks by hand, in double, from their plain numbers.
#include "lnt/core/agent_networks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lnt {

void DenseEnsemble::check() const {
  if (members < 1 || widths.size() < 2 || weights.size() + 1 != widths.size() || biases.size() != weights.size())
    throw std::invalid_argument("DenseEnsemble: widths, weights and biases do not agree");
  for (size_t l = 0; l < weights.size(); ++l)
    if (weights[l].size() != static_cast<size_t>(members * widths[l] * widths[l + 1]) ||
        biases[l].size() != static_cast<size_t>(members * widths[l + 1]))
      throw std::invalid_argument("DenseEnsemble: layer " + std::to_string(l) + " has the wrong number of values");
}

void DenseEnsemble::evaluate(int64_t m, std::span<const float> input, std::span<float> out) const {
  std::vector<double> h(input.begin(), input.end()), next;
  for (size_t l = 0; l < weights.size(); ++l) {
    const int64_t in = widths[l], width = widths[l + 1];
    const float* w = weights[l].data() + m * in * width;
    const float* b = biases[l].data() + m * width;
    next.assign(static_cast<size_t>(width), 0.0);
    for (int64_t j = 0; j < width; ++j) next[static_cast<size_t>(j)] = b[j];
    for (int64_t i = 0; i < in; ++i) {
      const double x = h[static_cast<size_t>(i)];
      for (int64_t j = 0; j < width; ++j) next[static_cast<size_t>(j)] += x * w[i * width + j];
    }
    if (l + 1 < weights.size())
      for (double& v : next) v = std::max(v, 0.0);
    h.swap(next);
  }
  for (size_t j = 0; j < out.size(); ++j) out[j] = static_cast<float>(h[j]);
}

std::vector<float> box_action_scale(const Space& space) {
  std::vector<float> scale(space.low.size());
  for (size_t i = 0; i < scale.size(); ++i) scale[i] = 0.5f * (space.high[i] - space.low[i]);
  return scale;
}

void unit_action(const Space& space, std::span<const float> action, std::span<float> unit) {
  const std::vector<float> scale = box_action_scale(space);
  for (size_t i = 0; i < unit.size(); ++i)
    unit[i] = std::clamp((action[i] - space.low[i]) / scale[i] - 1.0f, -1.0f, 1.0f);
}

void AgentNetworks::check() const {
  // either network may be absent (no layers): a policy alone, or an abort test's critics alone
  const int64_t obs = observation_space.flat_size(), act = action_space.flat_size();
  const bool discrete = action_space.is_discrete();
  if (!policy.weights.empty()) {
    policy.check();
    // discrete: K members, a value per action; box: one network, the unit action before tanh
    if (policy.inputs() != obs || policy.outputs() != (discrete ? action_space.n : act) ||
        (!discrete && policy.members != 1))
      throw std::invalid_argument("the policy network does not fit the spaces (" + observation_space.describe() +
                                  " in, " + action_space.describe() + " out; a box policy is one network)");
  }
  if (!critics.weights.empty()) {
    critics.check();
    if (critics.inputs() != obs + (discrete ? 0 : act) || critics.outputs() != (discrete ? action_space.n : 1))
      throw std::invalid_argument("the critic networks do not fit the spaces (" + observation_space.describe() + ", " +
                                  action_space.describe() + ")");
  }
}

void AgentNetworks::act(std::span<const float> observation, Action& action) const {
  if (policy.weights.empty()) throw std::logic_error("AgentNetworks::act: there is no policy network");
  std::vector<float> out(static_cast<size_t>(policy.outputs()));
  if (!action_space.is_discrete()) {
    policy.evaluate(0, observation, out);
    const std::vector<float> scale = box_action_scale(action_space);
    action.values.resize(scale.size());
    for (size_t i = 0; i < scale.size(); ++i)
      action.values[i] = action_space.low[i] + (std::tanh(out[i]) + 1.0f) * scale[i];
    return;
  }
  std::vector<double> mean(out.size(), 0.0);
  for (int64_t m = 0; m < policy.members; ++m) {
    policy.evaluate(m, observation, out);
    for (size_t a = 0; a < out.size(); ++a) mean[a] += out[a];
  }
  action.index = std::max_element(mean.begin(), mean.end()) - mean.begin();  // the first of the highest
}

void AgentNetworks::q_values(std::span<const float> observation, const Action& action, std::span<float> values) const {
  if (critics.weights.empty()) throw std::logic_error("AgentNetworks::q_values: there are no critic networks");
  std::vector<float> input(observation.begin(), observation.end());
  if (!action_space.is_discrete()) {
    input.resize(observation.size() + action.values.size());
    unit_action(action_space, action.values, std::span<float>(input).subspan(observation.size()));
  }
  std::vector<float> out(static_cast<size_t>(critics.outputs()));
  const size_t column = action_space.is_discrete() ? static_cast<size_t>(action.index) : 0;
  for (int64_t m = 0; m < critics.members; ++m) {
    critics.evaluate(m, input, out);
    values[static_cast<size_t>(m)] = out[column];
  }
}

}  // namespace lnt
