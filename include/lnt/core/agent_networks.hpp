// The networks a trained agent acts and judges with, as plain numbers: what an
// export writes as ONNX and what lnt::Policy and lnt::AbortMonitor evaluate,
// with no optimiser, replay buffer or LibTorch attached.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "lnt/core/space.hpp"

namespace lnt {

// K multilayer perceptrons of one shape, ReLU after every hidden layer.
struct DenseEnsemble {
  int64_t members = 1;
  std::vector<int64_t> widths;              // inputs, the hidden widths, outputs
  std::vector<std::vector<float>> weights;  // per layer: [K, in, out], row-major
  std::vector<std::vector<float>> biases;   // per layer: [K, out]

  int64_t inputs() const { return widths.front(); }
  int64_t outputs() const { return widths.back(); }
  int64_t layers() const { return static_cast<int64_t>(weights.size()); }
  // Member m's outputs at one input row, accumulated in double (into `out`, size outputs()).
  void evaluate(int64_t m, std::span<const float> input, std::span<float> out) const;
  // Throws std::invalid_argument unless the widths, weights and biases agree.
  void check() const;
};

// A policy and its critics. Box actions: the policy is one network whose A outputs
// are the unit action before tanh (env action = low + (tanh + 1) (high - low) / 2);
// the critics read (s, unit action) and give one value each. Discrete actions: the
// policy's K members give a value per action and it takes the first argmax of
// their mean; the critics read s and give a value per action, of which the
// chosen action's column is Q_k(s, a).
struct AgentNetworks {
  Space observation_space, action_space;
  DenseEnsemble policy;
  DenseEnsemble critics;

  // The policy's action at `observation`: box values into action.values, or action.index.
  void act(std::span<const float> observation, Action& action) const;
  // Q_k(observation, action) for the K critics, into `values` (size critics.members).
  void q_values(std::span<const float> observation, const Action& action, std::span<float> values) const;
  // Throws std::invalid_argument unless the networks fit the spaces.
  void check() const;
};

// The scale of a box's actions, (high - low) / 2: env action = low + (unit + 1) scale.
std::vector<float> box_action_scale(const Space& action_space);
// An action in env units scaled to [-1, 1] (clamped), as the critics read it.
void unit_action(const Space& action_space, std::span<const float> action, std::span<float> unit);

}  // namespace lnt
