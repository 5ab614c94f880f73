// Deprecated: lnt/experiment/run_folder.hpp moved to lnt/run/run_folder.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/run_folder.hpp is deprecated: include lnt/run/run_folder.hpp")
#include "lnt/run/run_folder.hpp"
