// phases.csv: one row per phase of the loop (forward or reset), written as
// each episode ends, and what a run's summary says of them (reset success by
// where the phase began, the reset critics' calibration, forward falls).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/trainer/episode_record.hpp"

namespace lnt {

// The fixed columns of phases.csv, in order; the task's state variables follow as end_<name>.
const std::vector<std::string>& phase_columns();

// Appends the rows of each episode's phases to phases.csv, flushed; throws
// IoError naming the file when a row cannot be written.
class PhaseCsv {
 public:
  // Opens `path`; writes the header unless appending to an existing file,
  // whose header must be the one this lnt writes for `state_variables` (UserError otherwise).
  PhaseCsv(const std::filesystem::path& path, const std::vector<std::string>& state_variables, bool append);

  void write(const EpisodeRecord& record);

 private:
  void write_phase(const EpisodeRecord& record, const PhaseRecord& phase, bool reset);

  std::filesystem::path path_;
  std::ofstream out_;
  int64_t rows_ = 0;
};

// Keep the header and the rows of the first `episodes` episodes (a resumed run's checkpoint).
void truncate_phases(const std::filesystem::path& path, int64_t episodes);

// What summary.json says of the phases (its "phases" key), read back from phases.csv.
struct PhaseSummary {
  int64_t reset_phases = 0;        // Reset phases that took at least one step.
  int64_t reached = 0;             // Of those, the ones that reached the reset set (hand-backs too).
  int64_t began_fallen = 0;        // Of those, the ones that began in an irreversible state.
  int64_t reversible = 0;          // Of those, the ones that began in a reversible state...
  int64_t reversible_reached = 0;  // ... and reached the reset set.
  // The same over the second half of training (phases that began at or after total_steps / 2).
  int64_t second_half_reset_phases = 0;
  int64_t second_half_began_fallen = 0;
  int64_t second_half_reversible = 0;
  int64_t second_half_reversible_reached = 0;
  // Calibration: the reset critics' mean Q at a phase's first (s, a) minus the discounted reset return it
  // earned, averaged over the phases with a Q (positive: optimistic); over those that reached the reset set
  // the return is exact, over the others it was cut at T steps.
  int64_t calibrated_phases = 0;
  std::optional<double> calibration_bias;
  int64_t calibrated_reached = 0;
  std::optional<double> calibration_bias_reached;
  int64_t forward_phases = 0;  // Forward phases that took at least one step.
  int64_t forward_falls = 0;   // Forward phases that entered an irreversible state.
  std::optional<double> falls_per_forward_step;
};

void to_json(nlohmann::json& j, const PhaseSummary& s);
void from_json(const nlohmann::json& j, PhaseSummary& s);

// The summary of a phases.csv; nullopt when there is none. Throws UserError on a damaged file.
std::optional<PhaseSummary> summarise_phases(const std::filesystem::path& path, int64_t total_steps);

}  // namespace lnt
