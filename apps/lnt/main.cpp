// The lnt binary: the command line with lnt's own environments and algorithms.
#include "lnt/cli.hpp"

#ifdef LNT_EMBEDDED_PYTHON
#include "embedded.hpp"  // python/src: env.python's importer
#endif

int main(int argc, char** argv) {
#ifdef LNT_EMBEDDED_PYTHON
  lnt::python::install_embedded_python();
#endif
  return lnt::cli_main(argc, argv);
}
