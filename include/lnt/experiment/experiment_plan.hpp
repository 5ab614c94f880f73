// Deprecated: lnt/experiment/experiment_plan.hpp moved to lnt/sweep/experiment_plan.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/experiment_plan.hpp is deprecated: include lnt/sweep/experiment_plan.hpp")
#include "lnt/sweep/experiment_plan.hpp"
