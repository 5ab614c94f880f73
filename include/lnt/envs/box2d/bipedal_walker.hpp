// bipedal-walker: Gymnasium's BipedalWalker-v3 (normal terrain) on Box2D 2.4:
// a hull on two legs with hip and knee motors, 10 lidar rays, the shaped
// forward reward with -100 and termination when the hull touches the ground
// (the irreversible event), the two reset rewards of the report and a third
// that asks only for a walker standing still.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "lnt/core/environment.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/render/view.hpp"

namespace lnt {

// The reset rewards (maximum 0): the report's two, and stand_still.
enum class WalkerResetReward {
  // fn 1: hull horizontal and one leg straight on the ground, compared with
  // the initial observation s0: -(smoothL1(o[0], s0[0]) +
  // min(smoothL1(o[9,11,13], s0[9,11,13]), smoothL1(o[4,6,8], s0[4,6,8]))),
  // in [-5.6, 0]. s0 is the first observation, taken (as in Gymnasium) after
  // one zero-torque step, when the legs have just snapped onto the start pad.
  // reset_done is what the reward describes, with room for a standing walker's
  // sway: a foot on the ground, the hull within 0.1 rad of its start angle and
  // the reward above -0.25.
  equilibrium,
  // fn 2: hull horizontal and high: -5*[hull y < 4.7] - 5*|o[0]|, in
  // [-5 - 5 pi, 0]. reset_done when the hull is high and within 0.05 rad of level.
  // Both are used unshifted, on the report's scale (its Q_min are -5 and -50).
  hull_high,
  // Not in the report: a walker at rest, -(min(|o[0]|, 1) + min(|o[1]|, 1) +
  // min(|o[2]|, 1) + min(|o[3]|, 1)) (hull angle, its angular speed, the
  // hull's horizontal and vertical speed), in [-4, 0]. reset_done: a foot on
  // the ground, the hull within 0.1 rad of level and each speed below
  // kStillSpeed. A walking walker pays little (its speeds are small), so the
  // reset critic's value is dominated by the fall, which is what an early
  // abort is meant to see; with fn 2 a walker that is merely not high enough
  // pays -5 per step.
  stand_still,
};

// The smooth L1 loss (beta 1) averaged over the pairs: 0.5 d^2 for |d| < 1, |d| - 0.5 beyond.
double smooth_l1(std::span<const double> a, std::span<const double> b);

// Geometry and constants of BipedalWalker-v3 (Box2D units: metres = pixels / 30).
struct BipedalWalkerConstants {
  static constexpr double kFps = 50.0;
  static constexpr double kScale = 30.0;
  static constexpr double kMotorsTorque = 80.0;
  static constexpr double kSpeedHip = 4.0;
  static constexpr double kSpeedKnee = 6.0;
  static constexpr double kLidarRange = 160.0 / kScale;
  static constexpr double kInitialRandom = 5.0;
  static constexpr double kLegDown = -8.0 / kScale;
  static constexpr double kLegW = 8.0 / kScale, kLegH = 34.0 / kScale;
  static constexpr double kViewportW = 600.0, kViewportH = 400.0;
  static constexpr double kTerrainStep = 14.0 / kScale;
  static constexpr int kTerrainLength = 200;
  static constexpr double kTerrainHeight = kViewportH / kScale / 4.0;
  static constexpr int kTerrainGrass = 10;
  static constexpr int kTerrainStartpad = 20;
  static constexpr double kFriction = 2.5;
  static constexpr double kHullHigh = 4.7;           // fn 2's height threshold.
  static constexpr double kEquilibriumDone = -0.25;  // fn 1's reset_done: reward above this.
  static constexpr double kStillSpeed = 0.02;        // stand_still's reset_done: |o[1]|, |o[2]|, |o[3]| below this.
};

class BipedalWalker : public Environment {
 public:
  explicit BipedalWalker(WalkerResetReward reset_reward);
  ~BipedalWalker() override;

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }
  void reset(uint64_t seed, std::span<float> observation) override;
  StepResult step(const Action& action, std::span<float> observation) override;
  // The seed (in two exact halves) and every action since reset: load_state
  // replays them, so a restored walker continues bit for bit.
  std::vector<double> save_state() const override;
  void load_state(const std::vector<double>& state) override;

  // The reset reward of an observation (needs the initial one for fn 1).
  double reset_reward(std::span<const float> observation) const;
  bool reset_done(std::span<const float> observation) const;

  // For drawing and tests: the terrain polyline, and the outlines (world
  // coordinates) of the hull and the four leg segments.
  const std::vector<std::array<double, 2>>& terrain() const;
  std::vector<std::vector<std::array<double, 2>>> body_outlines() const;
  double hull_x() const;
  double hull_y() const;
  bool game_over() const;
  // The walker drawn on a software canvas, width x height pixels.
  std::unique_ptr<View> view(int width, int height) const;

 private:
  struct World;
  StepResult advance(const std::array<float, 4>& action, std::span<float> observation);

  WalkerResetReward reset_reward_;
  Space observation_space_;
  Space action_space_;
  std::unique_ptr<World> world_;
  uint64_t seed_ = 0;
  std::vector<float> actions_;       // Every action since reset, 4 per step.
  std::array<float, 24> initial_{};  // s0, the observation after reset.
};

// The registered task "bipedal-walker", with its three reset rewards.
EnvSpec bipedal_walker_spec();

}  // namespace lnt
