// The build this lnt came from: its commit (with "-modified" when the sources
// differed from it), build type and compiler, as every summary.json records them.
#pragma once

#include <nlohmann/json.hpp>

namespace lnt {

// {"commit": ..., "build_type": ..., "compiler": ...}
nlohmann::json build_info();

}  // namespace lnt
