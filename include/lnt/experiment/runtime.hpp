// Deprecated: lnt/experiment/runtime.hpp moved to lnt/run/runtime.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/runtime.hpp is deprecated: include lnt/run/runtime.hpp")
#include "lnt/run/runtime.hpp"
