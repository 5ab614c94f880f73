// Deprecated: lnt/experiment/experiment.hpp became lnt/run/run.hpp, and its
// run_experiment and resume_experiment are lnt::train_run and lnt::resume_run
// (CHANGELOG.md); the old names stay, deprecated, for a release.
#pragma once

#pragma message("lnt/experiment/experiment.hpp is deprecated: include lnt/run/run.hpp")
#include "lnt/run/run.hpp"
