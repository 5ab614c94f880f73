// Deprecated: lnt/experiment/statistics.hpp moved to lnt/core/statistics.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/statistics.hpp is deprecated: include lnt/core/statistics.hpp")
#include "lnt/core/statistics.hpp"
