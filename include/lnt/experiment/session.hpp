// Deprecated: lnt/experiment/session.hpp moved to lnt/run/session.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/session.hpp is deprecated: include lnt/run/session.hpp")
#include "lnt/run/session.hpp"
