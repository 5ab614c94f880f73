// The whole lnt command line with the corridor registered: `corridor-lnt
// check-env corridor`, `corridor-lnt train corridor-lnt.toml`, `corridor-lnt sweep
// corridor-lnt.toml --seeds 3`, `corridor-lnt eval RUN`, ... Sweep runs start this
// program again, so they know the corridor too.
#include <lnt/cli.hpp>

#include "corridor.hpp"

int main(int argc, char** argv) {
  corridor::register_corridor();
  return lnt::cli_main(argc, argv);
}
