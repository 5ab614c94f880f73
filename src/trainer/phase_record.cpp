// Phase records: outcome names and the reset critics' spread.
#include "lnt/trainer/phase_record.hpp"

#include <algorithm>
#include <numeric>

namespace lnt {

const char* to_string(PhaseOutcome outcome) {
  switch (outcome) {
    case PhaseOutcome::horizon:
      return "horizon";
    case PhaseOutcome::aborted:
      return "aborted";
    case PhaseOutcome::terminated:
      return "terminated";
    case PhaseOutcome::reached:
      return "reached";
    case PhaseOutcome::already_there:
      return "already_there";
    case PhaseOutcome::failed:
      return "failed";
    case PhaseOutcome::fell:
      return "fell";
    case PhaseOutcome::handed_back:
      return "handed_back";
    case PhaseOutcome::gave_up:
      return "gave_up";
    case PhaseOutcome::simulation_failure:
      return "simulation_failure";
  }
  return "?";
}

QSpread QSpread::of(std::span<const float> values) {
  QSpread q;
  if (values.empty()) return q;
  q.mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
  q.min = *std::min_element(values.begin(), values.end());
  q.max = *std::max_element(values.begin(), values.end());
  return q;
}

}  // namespace lnt
