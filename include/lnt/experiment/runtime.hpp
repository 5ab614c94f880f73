// Process settings for training: one intra-op thread for libtorch and OpenBLAS
// (parallelism comes from running agents and runs side by side instead), an
// allocator that keeps freed tensor memory instead of returning it to the
// system at every update, and a check that libtorch is not on the reference BLAS.
#pragma once

#include <string>

namespace lnt {

// Set libtorch and OpenBLAS to one thread each and tune malloc. Returns a
// warning to print (empty when all is well), e.g. when the reference BLAS is in use.
std::string configure_runtime();

// The name of the BLAS libtorch's matrix products go through ("openblas", "reference", ...).
std::string blas_backend();

}  // namespace lnt
