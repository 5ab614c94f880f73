// Deprecated: lnt/experiment/run_summary.hpp moved to lnt/run/run_summary.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/run_summary.hpp is deprecated: include lnt/run/run_summary.hpp")
#include "lnt/run/run_summary.hpp"
