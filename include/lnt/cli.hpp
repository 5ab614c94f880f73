// The whole lnt command line as a function: a program that registers its own
// environments (EnvRegistry::global().add) or algorithms and then calls
// cli_main is a complete lnt, every subcommand included (train, eval, sweep,
// check-env, render, ...). Sweep runs and Slurm tasks start the same
// executable again, so they see the same registrations. Link lnt::cli.
#pragma once

#include "lnt/run/package_dir.hpp"

namespace lnt {

// Parse argv as the lnt binary does, run the subcommand, and return the
// process exit code (0 done, 1 a failed run, 2 bad input).
int cli_main(int argc, char** argv);

}  // namespace lnt
