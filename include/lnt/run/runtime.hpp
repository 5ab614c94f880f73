// Process settings for training: one intra-op thread for libtorch and OpenBLAS
// (parallelism comes from running agents and runs side by side instead), an
// allocator that keeps freed tensor memory instead of returning it to the
// system at every update, a check that libtorch is not on the reference BLAS,
// and signals that stop a run cleanly.
#pragma once

#include <filesystem>
#include <string>

namespace lnt {

// The running binary's own path (/proc/self/exe); empty when it cannot be read.
std::filesystem::path own_executable();

// Set libtorch and OpenBLAS to one thread each and tune malloc. Returns a
// warning to print (empty when all is well), e.g. when the reference BLAS is in use.
std::string configure_runtime();

// The name of the BLAS libtorch's matrix products go through ("openblas", "reference", ...).
std::string blas_backend();
// OpenBLAS's own thread count, or -1 when the BLAS is another one.
int openblas_threads();
// The kernels OpenBLAS runs ("SkylakeX", "Haswell", ...), or empty when the BLAS is another one.
std::string blas_kernel();
// The BLAS and its kernels, for a report: "openblas, SkylakeX kernels", and
// "(as OPENBLAS_CORETYPE says)" when the environment chose them.
std::string describe_blas();

// Let SIGTERM, and SIGINT unless the process was started ignoring it (a
// background job), ask a running experiment to stop after the current
// episode, with its checkpoint, summary and plots written as at the end of a
// run. A second signal ends the process at once. Blocking calls such as
// waitpid return with EINTR when one arrives. SIGXFSZ is ignored: a file
// growing past `ulimit -f` fails to write (IoError) instead of killing the run.
void install_stop_handlers();
// The signal that asked for a stop, or 0.
int stop_signal();

// When $LNT_PARENT_PID names this process's parent (`lnt sweep` sets it for
// its runs), a SIGHUP comes when the parent dies, even by SIGKILL, and the run
// stops as for a first SIGTERM: cleanly, checkpointed.
void stop_when_parent_dies();

}  // namespace lnt
