// The corridor: a user-defined environment outside the lnt source tree, with a
// cliff at its left end. The task rewards standing at the far right end; the
// reset task is to come back to the start; falling off the cliff is forever.
// Shared by the two programs of this example (corridor.cpp, corridor_lnt.cpp).
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include <lnt/lnt.hpp>

namespace corridor {

class Corridor : public lnt::Environment {
 public:
  static constexpr int64_t kStart = 2;  // cell 0 is the cliff
  // `length` cells, 0 .. length - 1: its parameter env.length (8 unless the config says).
  explicit Corridor(int64_t length = 8) : length_(length), obs_(lnt::Space::box(length, 0.0f, 1.0f)) {}

  const lnt::Space& observation_space() const override { return obs_; }
  const lnt::Space& action_space() const override { return act_; }

  void reset(uint64_t, std::span<float> o) override {
    cell_ = kStart;
    write(o);
  }

  lnt::StepResult step(const lnt::Action& a, std::span<float> o) override {
    if (cell_ != 0) cell_ = std::clamp<int64_t>(cell_ + (a.index == 1 ? 1 : -1), 0, length_ - 1);
    write(o);
    lnt::StepResult r;
    r.success = cell_ == length_ - 1;
    r.reward = r.success ? 0.0 : -1.0;
    r.reset_done = cell_ == kStart;
    r.reset_reward = r.reset_done ? 0.0 : -1.0;
    r.irreversible = cell_ == 0;
    return r;
  }

  // Its state, so that a run can be resumed from a checkpoint.
  std::vector<double> save_state() const override { return {static_cast<double>(cell_)}; }
  void load_state(const std::vector<double>& state) override { cell_ = static_cast<int64_t>(state.at(0)); }

 private:
  void write(std::span<float> o) const {
    std::fill(o.begin(), o.end(), 0.0f);
    o[static_cast<size_t>(cell_)] = 1.0f;
  }

  int64_t length_;
  lnt::Space obs_;
  lnt::Space act_ = lnt::Space::discrete(2);  // 0 left, 1 right
  int64_t cell_ = kStart;
};

// The corridor's spec, added to lnt's registry: from here on lnt knows "corridor".
inline lnt::EnvSpec register_corridor() {
  lnt::EnvSpec spec;
  spec.name = "corridor";
  spec.description = "a corridor with a cliff at its left end";
  spec.tags = {"example", "discrete"};
  spec.default_horizon = 20;
  // its two actions both leave the start, so no first step from reset() stays in the reset set
  spec.starts_in_reset_set = false;
  // its own key of [env], checked, documented and sweepable like lnt's: env.length = 12, --grid env.length=6,12
  spec.parameters = {{.name = "length",
                      .value = 8,
                      .type = lnt::EnvParameter::Type::integer,
                      .range = {.min = 4, .max = 64},
                      .doc = "cells of the corridor, the cliff and the goal included"}};
  spec.make = [](const lnt::EnvConfig& config) {
    return std::make_unique<Corridor>(static_cast<int64_t>(config.parameter("length")));
  };
  lnt::EnvRegistry::global().add(spec);
  return spec;
}

}  // namespace corridor
