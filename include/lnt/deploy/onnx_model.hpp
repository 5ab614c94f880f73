// An agent's networks as ONNX models, and back: the deterministic policy
// (observation in, action out, the action's scaling included) and the abort
// test (observation and proposed action in; the K reset critics' values, the
// ensemble's verdict under the abort rule, and Q_min out). Opset 17.
#pragma once

#include <string>

#include "lnt/core/abort_rule.hpp"
#include "lnt/core/agent_networks.hpp"

namespace lnt {

// The ONNX opset the models use, and the IR version it needs (runtimes from ONNX 1.10 on read it).
inline constexpr int kOnnxOpset = 17;
inline constexpr int kOnnxIrVersion = 8;

// Write the policy model: input "observation" [N, obs] float; output "action":
// [N, A] float in env units (box) or [N] int64 (discrete). Throws IoError naming the file;
// std::invalid_argument for networks that do not fit their spaces (AgentNetworks::check).
void write_policy_model(const AgentNetworks& networks, const std::string& path, const std::string& description);

// Write the abort-test model of a reset agent's networks: inputs "observation"
// [N, obs] float and "action" ([N, A] float in env units, or [N] int64); outputs
// "q_values" [N, K], "abort" [N] bool (true: veto) and "q_min" [] float.
void write_abort_model(const AgentNetworks& networks, AbortRule rule, double q_min, const std::string& path,
                       const std::string& description);

// The network stored in a model these functions wrote (its initializers).
// Throws UserError naming the file when it cannot be read or is not such a model.
DenseEnsemble read_model_network(const std::string& path);

}  // namespace lnt
