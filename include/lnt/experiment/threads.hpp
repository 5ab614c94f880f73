// Thread settings for training: one intra-op thread for libtorch and OpenBLAS
// (parallelism comes from running agents and runs side by side instead), and
// a check that libtorch is not on the slow reference BLAS.
#pragma once

#include <string>

namespace lnt {

// Set libtorch and OpenBLAS to one thread each. Returns a warning to print
// (empty when all is well), e.g. when the reference BLAS is in use.
std::string configure_threads();

// The name of the BLAS libtorch's matrix products go through ("openblas", "reference", ...).
std::string blas_backend();

}  // namespace lnt
