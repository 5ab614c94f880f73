// Deprecated: lnt/deploy/trained_run.hpp became lnt/run/trained_run.hpp (the
// loader of a trained run) and lnt/deploy/export_folder.hpp (an export read
// back); this forwarding header goes in the release after next.
#pragma once

#include "lnt/deploy/export_folder.hpp"
#include "lnt/run/trained_run.hpp"
