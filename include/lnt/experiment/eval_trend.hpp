// Deprecated: lnt/experiment/eval_trend.hpp moved to lnt/run/eval_trend.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/eval_trend.hpp is deprecated: include lnt/run/eval_trend.hpp")
#include "lnt/run/eval_trend.hpp"
