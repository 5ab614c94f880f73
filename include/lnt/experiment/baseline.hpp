// Deprecated: lnt/experiment/baseline.hpp moved to lnt/run/baseline.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/baseline.hpp is deprecated: include lnt/run/baseline.hpp")
#include "lnt/run/baseline.hpp"
