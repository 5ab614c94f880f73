// Deprecated: lnt/experiment/run_metrics.hpp moved to lnt/sweep/run_metrics.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/run_metrics.hpp is deprecated: include lnt/sweep/run_metrics.hpp")
#include "lnt/sweep/run_metrics.hpp"
