// Deprecated: lnt/experiment/slurm_job.hpp moved to lnt/sweep/slurm_job.hpp (CHANGELOG.md); this
// forwarding header goes in the release after next.
#pragma once

#pragma message("lnt/experiment/slurm_job.hpp is deprecated: include lnt/sweep/slurm_job.hpp")
#include "lnt/sweep/slurm_job.hpp"
