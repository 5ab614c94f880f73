// One intra-op thread, and the BLAS check.
#include "lnt/experiment/threads.hpp"

#include <dlfcn.h>

#include <torch/torch.h>

namespace lnt {

std::string blas_backend() {
  // OpenBLAS exports its own entry points; the reference BLAS does not.
  if (dlsym(RTLD_DEFAULT, "openblas_get_config")) return "openblas";
  if (dlsym(RTLD_DEFAULT, "bli_info_get_version_str")) return "blis";
  if (dlsym(RTLD_DEFAULT, "MKL_Get_Max_Threads")) return "mkl";
  return "reference";
}

std::string configure_threads() {
  torch::set_num_threads(1);
  if (auto set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  if (blas_backend() == "reference")
    return "warning: libtorch is using the reference BLAS, which is about 13x slower; "
           "install libopenblas-dev (scripts/setup.sh does)";
  return {};
}

}  // namespace lnt
