// Spaces as JSON, for export.json: {"kind": "discrete", "n": 4} or
// {"kind": "box", "low": [...], "high": [...]}, an infinite bound as "inf" or "-inf".
#pragma once

#include <nlohmann/json.hpp>

#include "lnt/core/space.hpp"

namespace lnt {

nlohmann::json space_json(const Space& space);
// Throws UserError when `json` is not such a space.
Space space_from_json(const nlohmann::json& json);

}  // namespace lnt
