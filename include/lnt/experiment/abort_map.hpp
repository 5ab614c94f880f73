// Deprecated: lnt/experiment/abort_map.hpp moved to lnt/run/abort_map.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/abort_map.hpp is deprecated: include lnt/run/abort_map.hpp")
#include "lnt/run/abort_map.hpp"
