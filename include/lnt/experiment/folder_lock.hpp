// Deprecated: lnt/experiment/folder_lock.hpp moved to lnt/run/folder_lock.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/folder_lock.hpp is deprecated: include lnt/run/folder_lock.hpp")
#include "lnt/run/folder_lock.hpp"
