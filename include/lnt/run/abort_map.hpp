// Where early aborts happened, counted per cell on environments with the
// GridCells facet (the gridworlds), for the summary and its heat map. The
// trainer only says when an abort happens; this counts where.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "lnt/core/environment.hpp"
#include "lnt/envs/grid_cells.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/trainer/trainer.hpp"

namespace lnt {

class AbortMap {
 public:
  // Counts nothing unless `env` has the GridCells facet.
  explicit AbortMap(const Environment& env);
  // Count the trainer's early aborts from now on; this map must outlive it.
  void attach(Trainer& trainer);

  bool active() const { return grid_ != nullptr; }
  const std::vector<int64_t>& aborts_by_cell() const { return aborts_; }

  // The counts for a checkpoint, and back (an old checkpoint kept them in the trainer's counters).
  nlohmann::json state() const { return aborts_; }
  void load_state(const nlohmann::json& checkpoint);
  // The summary's "grid" section; nullopt without a grid.
  std::optional<AbortMapSummary> summary() const;

 private:
  const GridCells* grid_;
  std::vector<int64_t> aborts_;
};

}  // namespace lnt
