// What a program asks a sweep to be: configs (or one experiment file at a
// tier), seeds, grid axes, overrides and the out folder. `lnt sweep` fills it
// from its command line; a program of its own fills it directly, and
// describe_sweep (sweep_plan.hpp) turns it into a Sweep.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace lnt {

struct SweepRequest {
  std::vector<std::string> configs;    // Config files, one group of runs each; or one experiment file.
  std::vector<std::string> overrides;  // key=value applied to every run.
  std::vector<std::string> grid;       // key=v1,v2,...: one grid axis each.
  std::string tier;                    // Budget tier of an experiment file; empty: its default.
  int seeds = 0;                       // Seeds 0 .. seeds-1 per cell; 0: the experiment's (3 for configs).
  std::filesystem::path out;           // Folder of the runs and results; empty: runs/sweep or runs/NAME/TIER.
};

}  // namespace lnt
