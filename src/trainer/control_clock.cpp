// The real-time loop's control clock (control_clock.hpp).
#include "lnt/trainer/control_clock.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace lnt {

namespace {

double milliseconds(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

}  // namespace

void MillisecondHistogram::add(double ms) {
  int bin = kBins - 1;
  if (ms < 10.0)
    bin = std::max(0, static_cast<int>(ms * 100.0));
  else if (ms < 1000.0)
    bin = kFineBins + static_cast<int>(ms - 10.0);
  ++bins_[static_cast<size_t>(std::min(bin, kBins - 1))];
  ++count_;
  max_ = std::max(max_, ms);
}

double MillisecondHistogram::upper_edge(int bin) {
  if (bin < kFineBins) return 0.01 * (bin + 1);
  if (bin < kFineBins + kCoarseBins) return 10.0 + (bin - kFineBins + 1);
  return std::numeric_limits<double>::infinity();
}

double MillisecondHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<int64_t>(std::ceil(q * static_cast<double>(count_)));
  int64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<size_t>(b)];
    if (seen >= std::max<int64_t>(rank, 1)) return std::min(upper_edge(b), max_);
  }
  return max_;
}

nlohmann::json MillisecondHistogram::state() const {
  nlohmann::json bins = nlohmann::json::object();
  for (int b = 0; b < kBins; ++b)
    if (bins_[static_cast<size_t>(b)]) bins[std::to_string(b)] = bins_[static_cast<size_t>(b)];
  return {{"bins", bins}, {"max", max_}};
}

void MillisecondHistogram::load_state(const nlohmann::json& state) {
  bins_.fill(0);
  count_ = 0;
  for (const auto& [key, value] : state.at("bins").items()) {
    const int b = std::stoi(key);
    if (b < 0 || b >= kBins) throw std::invalid_argument("MillisecondHistogram: bin " + key + " out of range");
    bins_[static_cast<size_t>(b)] = value.get<int64_t>();
    count_ += bins_[static_cast<size_t>(b)];
  }
  max_ = state.at("max").get<double>();
}

ControlClock::ControlClock(double hz) : hz_(hz) {
  if (!(hz > 0.0) || !std::isfinite(hz)) throw std::invalid_argument("ControlClock: the rate must be positive");
  period_length_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
}

void ControlClock::before_step() {
  const Clock::time_point now = Clock::now();
  if (fresh_) {
    if (held_at_ != Clock::time_point{}) {  // the system goes on after a hold
      ++holds_;
      held_seconds_ += std::chrono::duration<double>(now - held_at_).count();
    }
    held_at_ = {};
    fresh_ = false;
    tick_ = now;
    ++ticks_;
    return;
  }
  latency_.add(milliseconds(now - observed_));
  const Clock::time_point due = tick_ + period_length_;
  const Clock::time_point previous = tick_;
  if (now > due) {
    ++missed_ticks_;  // the action is late for its tick: it goes out now, and the clock counts from here
    tick_ = now;
  } else {
    std::this_thread::sleep_until(due);
    tick_ = Clock::now();
  }
  if (tick_ - due > period_length_ / 10) ++late_ticks_;
  period_.add(milliseconds(tick_ - previous));
  ++ticks_;
}

void ControlClock::after_step() { observed_ = Clock::now(); }

void ControlClock::hold() {
  if (fresh_) return;
  fresh_ = true;
  held_at_ = Clock::now();
}

nlohmann::json ControlClock::summary() const {
  auto percentiles = [](const MillisecondHistogram& h) {
    return nlohmann::json{{"count", h.count()},      {"p50", h.quantile(0.5)},    {"p90", h.quantile(0.9)},
                          {"p99", h.quantile(0.99)}, {"p999", h.quantile(0.999)}, {"max", h.max()}};
  };
  return {{"control_hz", hz_},
          {"ticks", ticks_},
          {"missed_ticks", missed_ticks_},
          {"late_ticks", late_ticks_},
          {"holds", holds_},
          {"held_seconds", held_seconds_},
          {"latency_ms", percentiles(latency_)},
          {"period_ms", percentiles(period_)}};
}

std::string ControlClock::histogram_csv() const {
  std::ostringstream csv;
  csv << "upper_ms,latency,period\n";
  for (int b = 0; b < MillisecondHistogram::kBins; ++b) {
    const int64_t l = latency_.bins()[static_cast<size_t>(b)], p = period_.bins()[static_cast<size_t>(b)];
    if (l == 0 && p == 0) continue;
    const double edge = MillisecondHistogram::upper_edge(b);
    if (std::isinf(edge))
      csv << "inf";
    else
      csv << edge;
    csv << "," << l << "," << p << "\n";
  }
  return csv.str();
}

nlohmann::json ControlClock::state() const {
  return {{"ticks", ticks_},          {"missed_ticks", missed_ticks_}, {"late_ticks", late_ticks_},
          {"holds", holds_},          {"held_seconds", held_seconds_}, {"latency", latency_.state()},
          {"period", period_.state()}};
}

void ControlClock::load_state(const nlohmann::json& state) {
  ticks_ = state.at("ticks").get<int64_t>();
  missed_ticks_ = state.at("missed_ticks").get<int64_t>();
  late_ticks_ = state.at("late_ticks").get<int64_t>();
  holds_ = state.at("holds").get<int64_t>();
  held_seconds_ = state.at("held_seconds").get<double>();
  latency_.load_state(state.at("latency"));
  period_.load_state(state.at("period"));
  fresh_ = true;  // a resumed run starts on a new tick
  held_at_ = {};
}

}  // namespace lnt
