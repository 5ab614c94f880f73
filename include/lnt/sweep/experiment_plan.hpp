// An experiment: base configs, a grid of overrides and seeds, at one budget
// tier, expanded into the runs `lnt sweep` makes. Read from an experiment file
// (experiments/*.toml, format in docs/experiments.md) or built from the
// command line (configs, --grid, --seeds). Every problem is a ConfigError
// naming the file and key, found before any run starts.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "lnt/config/config_loader.hpp"
#include "lnt/sweep/slurm_job.hpp"

namespace lnt {

// One grid dimension: a config key and the values it takes (override text, in TOML syntax).
struct GridAxis {
  std::string key;                  // "lnt.reset_attempts".
  std::vector<std::string> values;  // "1", "2", "\"realistic\"", ...
  std::vector<std::string> labels;  // The same values for names and tables: 1, 2, realistic.
};

// A budget: `quick` (a minute, for tests), `local` (a 2-core machine), `paper` (a cluster).
struct ExperimentTier {
  std::string name;
  std::string description;
  int seeds = 0;                       // 0: the experiment's.
  std::vector<std::string> overrides;  // key=value for every run of the tier.
  SlurmOptions slurm;                  // On top of the experiment's [slurm], for `--backend slurm`.

  void fields(FieldVisitor& f);  // The keys of [tiers.NAME], but set and slurm.
};

// What an experiment file declares.
struct ExperimentSpec {
  std::string name;                    // The file's stem unless given: folder and titles.
  std::string title;                   // What it shows, one line.
  std::string paper;                   // The paper's numbers to set beside ours.
  std::filesystem::path file;          // Empty when built from the command line.
  std::vector<std::string> configs;    // Base configs, each run over the whole grid.
  std::vector<std::string> baselines;  // Configs run once per seed, not over the grid.
  std::vector<GridAxis> grid;          // In the file's order.
  int seeds = 3;
  std::vector<std::string> metrics;    // Figures to table and plot (run_metrics names).
  std::vector<std::string> overrides;  // key=value for every run.
  std::vector<std::string> trade_off;  // Two metrics plotted against each other, or empty.
  std::vector<std::string> headline;   // headline.md's metrics against the status quo; trade_off if empty.
  std::vector<ExperimentTier> tiers;   // In the file's order.
  SlurmOptions slurm;                  // [slurm]: submission options of `--backend slurm`.
  std::string default_tier;            // "local" if there is one, else the first.

  void fields(FieldVisitor& f);  // The keys of [experiment], but set.

  const ExperimentTier* find_tier(const std::string& name) const;
};

// Read an experiment file; configs and baselines are relative to its folder.
// Throws ConfigError naming the file and the key.
ExperimentSpec load_experiment_spec(const std::filesystem::path& file);

// Every key of an experiment file's [experiment], [tiers.NAME] and [slurm]
// tables (and [tiers.NAME.slurm]), from their field lists, as `lnt keys
// --experiment` prints them.
std::vector<KeyDoc> experiment_keys();

// Whether a TOML file is an experiment file (has an [experiment] table) rather than a config.
bool is_experiment_file(const std::filesystem::path& file);

// "key=v1,v2,..." from the command line as a grid axis; bare words are strings.
GridAxis parse_grid_option(const std::string& option);

// One run of an experiment: a cell (config x grid values) and a seed.
struct PlannedRun {
  std::string cell;         // "gridworld4x4-lnt reset_attempts=2": tables and figures.
  std::string config;       // The base config file.
  std::string config_name;  // Its stem.
  bool baseline = false;
  std::vector<std::pair<std::string, std::string>> grid;  // key -> label of this cell.
  int seed = 0;
  std::string name;                    // Run folder name: "gridworld4x4-lnt-reset_attempts=2-seed0".
  std::vector<std::string> overrides;  // Everything on top of the config file, seed and name included.
};

// Expand an experiment at a tier into its runs: configs x grid x seeds, then
// baselines x seeds; `extra` overrides apply to every run, after the tier's.
// Loads every run's exact config once, so a bad key or value fails here; with `check_configs` off
// (a plan read back, checked when it was made) it loads none, so that reading a sweep needs no
// environment a plugin registers.
std::vector<PlannedRun> plan_runs(const ExperimentSpec& spec, const ExperimentTier* tier,
                                  const std::vector<std::string>& extra, const std::filesystem::path& out,
                                  bool check_configs = true);

// Write a value as override text that keeps it a string whatever it looks like.
std::string toml_string(const std::string& value);

}  // namespace lnt
