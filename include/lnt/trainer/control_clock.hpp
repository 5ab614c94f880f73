// The real-time loop's control clock: env steps at a fixed control rate. Before
// each step it sleeps to the next tick; it measures the time from an
// observation to the action sent at the next step (the latency a robot sees),
// the period between steps, and the ticks whose action came late. After a hard
// reset, an evaluation or a checkpoint (the system held still) the next step
// starts a new tick: no latency, no miss.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "lnt/core/clock.hpp"

namespace lnt {

// Times in milliseconds counted in bins: 10 microseconds wide to 10 ms, 1 ms wide to 1 s, one above.
class MillisecondHistogram {
 public:
  static constexpr int kFineBins = 1000, kCoarseBins = 990, kBins = kFineBins + kCoarseBins + 1;
  void add(double ms);
  int64_t count() const { return count_; }
  double max() const { return max_; }
  // The upper edge of the bin in which the fraction q of the times lies (0 with none).
  double quantile(double q) const;
  // The upper edge of bin b, in ms (infinity for the last).
  static double upper_edge(int bin);
  const std::array<int64_t, kBins>& bins() const { return bins_; }

  nlohmann::json state() const;  // The non-empty bins and the maximum.
  void load_state(const nlohmann::json& state);

 private:
  std::array<int64_t, kBins> bins_{};
  int64_t count_ = 0;
  double max_ = 0.0;
};

class ControlClock {
 public:
  explicit ControlClock(double hz);

  // Right before an env step: wait for its tick (a late action is a missed tick, and the tick is
  // now), measuring the time since the observation the previous step returned.
  void before_step();
  // Right after the env step returned its observation.
  void after_step();
  // The system is held still (a hard reset, an evaluation, a checkpoint): the next step starts a new tick.
  void hold();

  double hz() const { return hz_; }
  int64_t ticks() const { return ticks_; }                // Env steps taken on the clock.
  int64_t missed_ticks() const { return missed_ticks_; }  // Steps whose action came after its tick.
  // Steps sent more than a tenth of a period after their tick, whatever the reason: a missed tick,
  // or a sleep that woke late (the system's scheduling).
  int64_t late_ticks() const { return late_ticks_; }
  int64_t holds() const { return holds_; }               // Steps that went on after a hold().
  double held_seconds() const { return held_seconds_; }  // From each of those holds to its step.
  // Observation to action: from a step's return to the next step's call, the sleep excluded.
  const MillisecondHistogram& latency() const { return latency_; }
  // Between the starts of consecutive steps on the clock.
  const MillisecondHistogram& period() const { return period_; }

  // What summary.json says of the clock: rate, ticks, misses, holds, latency and period percentiles.
  nlohmann::json summary() const;
  // control.csv: each non-empty bin's upper edge in ms with the latency and period counts.
  std::string histogram_csv() const;

  nlohmann::json state() const;  // For checkpoints: the counts and both histograms.
  void load_state(const nlohmann::json& state);

 private:
  double hz_;
  Clock::duration period_length_;
  Clock::time_point tick_{}, observed_{}, held_at_{};
  bool fresh_ = true;  // The next step starts a new tick.
  int64_t ticks_ = 0, missed_ticks_ = 0, late_ticks_ = 0, holds_ = 0;
  double held_seconds_ = 0.0;
  MillisecondHistogram latency_, period_;
};

}  // namespace lnt
