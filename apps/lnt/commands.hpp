// The subcommands of the lnt binary; each one's registration (subcommand.hpp),
// in the file of its code, calls one of these once the command line is parsed.
// Each returns the process exit code and throws lnt::UserError for bad input (exit 2).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "lnt/sweep/run_job.hpp"
#include "lnt/sweep/slurm_job.hpp"
#include "lnt/sweep/sweep_request.hpp"

namespace lnt {
struct RunSummary;
}  // namespace lnt

namespace lnt::cli {

// Settings of `lnt train`: what to train or resume (a sweep's RunAttempt), and what to show.
struct TrainOptions : RunAttempt {
  bool progress = true;            // Progress lines.
  bool plots = true;               // Plots at the end.
  bool plots_when_stopped = true;  // Also when a signal stops the run.
};

// run_commands.cpp: one run folder.
int run_train(TrainOptions options);
// The line `lnt train` ends with: status, counts, the deployed return beside idle's, success where the
// task defines it, numbers rounded to what they mean.
std::string end_of_run_line(const RunSummary& summary);
// Deployed evaluation of a run's forward policy over `episodes` episodes.
// The run's forward policy and the idle one on the run's own evaluation episodes; `json`: as JSON.
int run_eval(const std::string& run_dir, int64_t episodes, bool json = false);
// The ONNX export of a run folder (lnt/deploy/export.hpp) into `out` (empty: RUN/export).
int run_export(const std::string& run_dir, const std::string& out);
// Plots of one run folder, or a comparison of several into `out`.
int run_plot(const std::vector<std::string>& run_dirs, const std::string& out);

// registry_commands.cpp: what is registered.
// The registered environments.
int run_envs();
// Every config key (of one section, if given) with its default, range and doc; as Markdown, the
// reference docs/configuration.md.
int run_keys(const std::string& section, bool markdown, bool experiment);
// Every metric an experiment file may name (`metrics`, `trade_off`), with the way it
// improves and what it counts; as Markdown, the table of docs/experiments.md.
int run_metrics_list(bool markdown);
// The conformance checks of registered environments (all if `names` is empty).
int run_check_env(const std::vector<std::string>& names, int64_t steps);

// baseline.cpp: what doing nothing (the zero action) and uniform random
// actions score on a task, deployed, with 95% intervals over episodes; also as JSON.
int run_baseline(const std::vector<std::string>& tasks, int64_t episodes, int64_t horizon, bool markdown,
                 const std::string& json_out);

// Settings of `lnt sweep` (and `lnt demo`, a sweep over the bundled 4x4 configs): what the sweep
// is (the library's SweepRequest), how its runs are made, or what to do instead with its folder.
struct SweepOptions : SweepRequest {
  int jobs = 2;                   // Runs at once (one process each).
  bool overwrite = false;         // Start every run again, even those finished.
  std::string backend = "local";  // local: child processes here; slurm: one job array.
  SlurmOptions slurm;             // --slurm-* flags, over the experiment file's [slurm].
  std::string status;             // Instead: the state of each run of the sweep in this folder.
  std::string collect;            // Instead: the table and figures of the sweep in this folder.
  std::string archive;            // Instead: copy the compact outputs of the sweep in this folder...
  std::string into;               // ...into this one (results/NAME), where --collect rebuilds them.
  int task = -1;                  // Instead: make run number `task` of the sweep in `out` (a Slurm task).
};

// Run every cell (config x grid values) with every seed, skipping runs
// finished before and resuming interrupted ones; then print and write the
// comparison table and figures. Or submit them to Slurm, or show their
// state, collect their table, or make one of them. Returns the exit code.
int run_sweep(const SweepOptions& options);

// compare.cpp: two sets of runs (a run folder, a folder of run folders, or a
// sweep cell's PATH-seed* folders), metric by metric, with intervals and
// P(A better than B); `metrics` empty: the sweep table's. Also as JSON.
int run_compare(const std::string& a, const std::string& b, const std::vector<std::string>& metrics,
                const std::string& json_out);

// Settings of `lnt bench`.
struct BenchOptions {
  int64_t observations = 17;              // Observation size of the synthetic transitions.
  int64_t actions = 6;                    // Action size.
  std::vector<int64_t> hidden{256, 256};  // Hidden widths of actor and critics.
  double seconds = 3.0;                   // Measuring time per figure.
  bool python = false;                    // Also run the PyTorch reference (bench/sac_reference.py).
  bool mujoco = false;                    // Instead: simulation speed of the MuJoCo tasks vs mujoco-testspeed.
  std::string loop;                       // Instead: the training loop of this config, after its warm-up.
  std::vector<std::string> overrides;     // section.key=value for the loop's config.
  std::string json_out;                   // Also write the figures to this JSON file ("-": stdout).
};

// Where a bench's readable lines go: stdout, or stderr when its JSON goes to stdout.
std::ostream& bench_text_stream(const BenchOptions& options);
// Write a bench's figures to `path` ("-": stdout; empty: nowhere).
void write_bench_report(const nlohmann::json& report, const std::string& path);

// FLOP/s of one thread's 256x256x256 matrix products through libtorch, over about `seconds`.
double gemm_rate(double seconds);
// Measure and print learner throughput. Returns the process exit code.
int run_bench(const BenchOptions& options);
// Measure and print the MuJoCo tasks' simulation speed against mujoco-testspeed.
int run_mujoco_bench(const BenchOptions& options);
// Time a config's real training loop after its warm-up: steps/s, FLOPs per
// step, the ceiling of the cores it uses, and where a step's time goes.
int run_loop_bench(const BenchOptions& options);

// Settings of `lnt render`.
struct RenderOptions {
  std::string run_dir;     // Run folder whose policies to roll out (or empty with env).
  std::string env;         // Or: a registered MuJoCo task, drawn at its initial state.
  std::string checkpoint;  // Checkpoint folder; empty: RUN_DIR/checkpoints.
  std::string out;         // .mp4 (every step) or .png (a strip of `frames` steps).
  int frames = 6;          // Moments in a PNG strip.
  int width = 640, height = 480;
  int64_t steps = 0;  // Steps per phase; 0: the run's horizon T.
  int64_t seed = 0;   // Seed of the initial state.
};

// Draw a rollout (forward, then reset policy) or an initial state offscreen.
int run_render(const RenderOptions& options);

// The folder of the bundled configs (beside the binary, or installed).
std::string bundled_config_dir();

}  // namespace lnt::cli
