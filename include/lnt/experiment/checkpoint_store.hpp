// Deprecated: lnt/experiment/checkpoint_store.hpp moved to lnt/run/checkpoint_store.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/checkpoint_store.hpp is deprecated: include lnt/run/checkpoint_store.hpp")
#include "lnt/run/checkpoint_store.hpp"
