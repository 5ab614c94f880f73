// Early aborts per grid cell.
#include "lnt/run/abort_map.hpp"

#include <stdexcept>

#include "lnt/envs/gridworld.hpp"

namespace lnt {

AbortMap::AbortMap(const Environment& env) : grid_(dynamic_cast<const GridCells*>(&env)) {
  if (grid_) {
    const GridLayout& layout = *grid_->grid_layout();
    aborts_.assign(static_cast<size_t>(layout.rows * layout.cols), 0);
  }
}

void AbortMap::attach(Trainer& trainer) {
  if (!grid_) return;
  trainer.on_early_abort([this](const Environment&) {
    const int64_t cell = grid_->grid_cell();
    if (cell >= 0 && cell < static_cast<int64_t>(aborts_.size())) ++aborts_[static_cast<size_t>(cell)];
  });
}

void AbortMap::load_state(const nlohmann::json& checkpoint) {
  if (!grid_) return;
  nlohmann::json saved;
  if (checkpoint.contains("aborts_by_cell"))
    saved = checkpoint["aborts_by_cell"];
  else if (checkpoint.contains("trainer") && checkpoint["trainer"]["counters"].contains("aborts_by_cell"))
    saved = checkpoint["trainer"]["counters"]["aborts_by_cell"];
  else
    return;
  auto counts = saved.get<std::vector<int64_t>>();
  if (counts.size() != aborts_.size()) throw std::invalid_argument("AbortMap::load_state: the grid's size differs");
  aborts_ = std::move(counts);
}

std::optional<AbortMapSummary> AbortMap::summary() const {
  if (!grid_) return std::nullopt;
  const GridLayout& layout = *grid_->grid_layout();
  AbortMapSummary s;
  s.rows = layout.rows;
  s.cols = layout.cols;
  s.cells = layout.cells;
  s.aborts_by_cell = aborts_;
  int64_t total = 0;
  for (size_t c = 0; c < aborts_.size(); ++c) {
    const auto cell = static_cast<int64_t>(c);
    total += aborts_[c];
    if (grid_is_absorbing(layout, cell))
      s.aborts_in_absorbing += aborts_[c];
    else if (grid_next_to_absorbing(layout, cell))
      s.aborts_next_to_absorbing += aborts_[c];
  }
  s.fraction_aborts_next_to_absorbing = total ? static_cast<double>(s.aborts_next_to_absorbing) / total : 0.0;
  return s;
}

}  // namespace lnt
