// Deprecated: lnt/experiment/seed_aggregate.hpp moved to lnt/sweep/seed_aggregate.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/seed_aggregate.hpp is deprecated: include lnt/sweep/seed_aggregate.hpp")
#include "lnt/sweep/seed_aggregate.hpp"
