// An export folder (`lnt export`) read back: whether a folder is one, its
// export.json, and the networks its models hold, for lnt::Policy and
// lnt::AbortMonitor loaded from an export instead of a run.
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "lnt/core/agent_networks.hpp"

namespace lnt {

// True when `path` is a folder `lnt export` wrote (it holds export.json).
bool is_export_folder(const std::filesystem::path& path);
// An export folder's export.json; throws UserError when it is not one lnt wrote.
nlohmann::json read_export_description(const std::filesystem::path& folder);
// The export's spaces and the network its model `model` ("forward_policy",
// "reset_policy", "abort_test") holds, as the policy or (abort_test) the critics.
// Throws UserError naming what is missing or damaged.
AgentNetworks exported_networks(const std::filesystem::path& folder, const nlohmann::json& description,
                                const std::string& model);

}  // namespace lnt
