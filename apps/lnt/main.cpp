// The lnt binary: the command line with lnt's own environments and algorithms.
#include "lnt/cli.hpp"

int main(int argc, char** argv) { return lnt::cli_main(argc, argv); }
