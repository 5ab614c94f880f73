// Deprecated: the early-abort rules moved to lnt/core/abort_rule.hpp (the run's
// vocabulary, which deploy/ uses without the trainer); this forwarding header
// goes in the release after next.
#pragma once

#include "lnt/core/abort_rule.hpp"
