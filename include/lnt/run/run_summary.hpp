// summary.json, typed: what a run did, written once at its end and read back
// by `lnt train`, `lnt sweep`, user code and the plot script (same keys).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/seeds.hpp"
#include "lnt/run/eval_trend.hpp"
#include "lnt/run/phase_csv.hpp"
#include "lnt/trainer/evaluation.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EvalResult, episodes, mean_return, success_rate, irreversible_rate)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EvalTrend, last_k, evaluations, last_k_return, last_k_success, return_auc,
                                   success_auc)

// Where early aborts happened on a grid (environments with the GridCells facet).
struct AbortMapSummary {
  int64_t rows = 0;
  int64_t cols = 0;
  std::vector<std::string> cells;        // The layout, one string per row.
  std::vector<int64_t> aborts_by_cell;   // Early aborts per cell, row-major.
  int64_t aborts_next_to_absorbing = 0;  // Made in time: on a cell next to an absorbing one.
  int64_t aborts_in_absorbing = 0;       // Too late: the system had already fallen.
  double fraction_aborts_next_to_absorbing = 0.0;
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AbortMapSummary, rows, cols, cells, aborts_by_cell, aborts_next_to_absorbing,
                                   aborts_in_absorbing, fraction_aborts_next_to_absorbing)

// How a run ended.
enum class RunStatus {
  completed,    // It took all its steps.
  interrupted,  // By a signal, with a checkpoint: `lnt train --resume` continues it.
  stalled,      // Every forward episode was vetoed before its first step, at the start.
  failed,       // A numerical error (a NaN loss, say), the environment or a callback stopped it.
  stopped,      // A callback ended it before its budget (run/callbacks.hpp), with a checkpoint: a finished
                // run, which `lnt train --resume` continues as it would an interrupted one.
};
inline const Choices<RunStatus> kRunStatuses{{"completed", RunStatus::completed},
                                             {"interrupted", RunStatus::interrupted},
                                             {"stalled", RunStatus::stalled},
                                             {"failed", RunStatus::failed},
                                             {"stopped", RunStatus::stopped}};
inline std::string to_string(RunStatus status) { return name_of(kRunStatuses, status); }

struct RunSummary {
  RunStatus status = RunStatus::completed;
  std::string message;  // Why, when not completed.
  std::string run;      // The run folder's name.
  std::string env;
  Mode mode = Mode::lnt;
  int64_t seed = 0;
  int64_t total_steps = 0;
  int64_t horizon = 0;
  double q_min = 0.0;
  int64_t reset_attempts_budget = 0;  // N.
  AbortRule abort_rule = AbortRule::realistic;
  int64_t reset_ensemble_size = 0;  // K of the reset agent; 0 without one.
  TrainerCounters counters;
  double lifetime_reward_per_step = 0.0;  // Mean forward reward over every env step.
  EvalResult final_eval;                  // The deployed forward policy at the end.
  // The zero action (idle) on the same episodes as final_eval: what doing
  // nothing scores. Absent in summaries from before it was written.
  std::optional<EvalResult> idle_eval;
  // The deployed policy over the run: last-K mean and area under the curve.
  // read_run_summary computes it for a summary written before it existed.
  std::optional<EvalTrend> eval_trend;
  bool resumed = false;
  double wall_seconds = 0.0;
  double env_steps_per_second = 0.0;
  std::optional<AbortMapSummary> grid;
  // Which protocol ran (lnt.protocol); absent in summaries from before it existed (lnt's own).
  std::optional<Protocol> protocol;
  // What phases.csv says: reset success by where phases began, the reset critics' calibration, forward falls.
  std::optional<PhaseSummary> phases;
  // The build that wrote it: commit, build type, compiler (absent in older summaries).
  std::optional<nlohmann::json> build;
  // The real-time loop's control clock and learner (lnt.real_time_hz > 0): ticks, missed ticks, holds,
  // the latency from observation to action and the control period in ms (p50 ... max), and the
  // updates per env step the learner achieved. Absent for the synchronous loop.
  std::optional<nlohmann::json> real_time;

  // Hard resets per forward episode (status quo: 1).
  // Episodes that took at least one env step (an older summary, which did not count the empty ones: all).
  int64_t forward_episodes() const { return counters.episodes - std::max<int64_t>(counters.empty_episodes, 0); }
  double hard_resets_per_episode() const {
    return static_cast<double>(counters.hard_resets) / std::max<double>(1.0, static_cast<double>(forward_episodes()));
  }
};

// The seed of the first episode of a run's deployed evaluations (episode e: + e).
inline uint64_t evaluation_seed(int64_t run_seed) { return derived_seed(run_seed, SeedUse::evaluation); }

void to_json(nlohmann::json& j, const RunSummary& s);
void from_json(const nlohmann::json& j, RunSummary& s);

// Read a run folder's summary.json; throws UserError naming the file when it
// is missing or not a summary. A summary without an eval_trend gets one from
// the folder's progress.csv and config.toml (run.eval_last_k, default 5); one
// without idle_eval gets it by running the zero action on the task of the
// folder's config.toml, on the final evaluation's episodes (none if that fails).
RunSummary read_run_summary(const std::filesystem::path& folder);

}  // namespace lnt
