// One intra-op thread, malloc settings, the BLAS check and its kernels, and the stop signals.
#include "lnt/run/runtime.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

#include <torch/torch.h>

namespace lnt {

std::filesystem::path own_executable() {
  std::error_code ec;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path() : self;
}

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int signal) {
  if (g_stop_signal != 0) {  // asked twice: stop now
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  g_stop_signal = signal;
}

}  // namespace

void install_stop_handlers() {
  // no SA_RESTART: a blocking wait returns (EINTR) so that the caller can act on the signal
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGTERM, &action, nullptr);
  struct sigaction previous {};
  sigaction(SIGINT, nullptr, &previous);
  if (previous.sa_handler != SIG_IGN) sigaction(SIGINT, &action, nullptr);
  // past the file size limit (ulimit -f) a write fails, and the run names the file, instead of dying
  std::signal(SIGXFSZ, SIG_IGN);
}

int stop_signal() { return g_stop_signal; }

namespace {

// The parent died: stop as for a first SIGTERM, however often this comes.
extern "C" void on_parent_death(int signal) {
  if (g_stop_signal == 0) g_stop_signal = signal;
}

}  // namespace

void stop_when_parent_dies() {
  const char* parent = std::getenv("LNT_PARENT_PID");
  if (!parent) return;
  // SIGHUP, not SIGTERM: the kernel may send the parent-death signal more than
  // once (measured: twice under load), and a second SIGTERM means "stop now"
  struct sigaction action {};
  action.sa_handler = on_parent_death;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGHUP, &action, nullptr);
  prctl(PR_SET_PDEATHSIG, SIGHUP);
  // the parent may have died before the line above: then no signal would come
  if (std::to_string(getppid()) != parent) raise(SIGHUP);
}

std::string blas_backend() {
  // OpenBLAS exports its own entry points; the reference BLAS does not.
  if (dlsym(RTLD_DEFAULT, "openblas_get_config")) return "openblas";
  if (dlsym(RTLD_DEFAULT, "bli_info_get_version_str")) return "blis";
  if (dlsym(RTLD_DEFAULT, "MKL_Get_Max_Threads")) return "mkl";
  return "reference";
}

int openblas_threads() {
  if (auto get = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"))) return get();
  return -1;
}

std::string blas_kernel() {
  if (auto name = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_corename"))) return name();
  return {};
}

std::string describe_blas() {
  const std::string kernel = blas_kernel();
  if (kernel.empty()) return blas_backend();
  // the environment may choose them (OPENBLAS_CORETYPE), and older ones than the CPU has
  const bool chosen = std::getenv("OPENBLAS_CORETYPE") != nullptr;
  return blas_backend() + ", " + kernel + " kernels" + (chosen ? " (as OPENBLAS_CORETYPE says)" : "");
}

std::string configure_runtime() {
  torch::set_num_threads(1);
  // tensors of a few hundred KiB are freed and allocated again at every update:
  // served from the heap instead of fresh mmap pages, an update costs a third
  // (SAC 256-256, batch 256, measured: 47 s -> 16 s for 2,000 updates)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  if (auto set = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  if (blas_backend() == "reference")
    return "warning: libtorch is using the reference BLAS, which is about 13x slower; "
           "install libopenblas-dev (scripts/setup.sh does)";
  return {};
}

}  // namespace lnt
