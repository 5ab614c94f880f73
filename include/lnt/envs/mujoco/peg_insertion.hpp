// peg-insertion: a 7-joint arm and a block with a square hole. Two directions
// of the same system, for the curriculum experiment: `insert` starts with the
// peg out and inserts it, its reset task removes it again; `remove` starts
// with the peg in the hole and pulls it out, its reset task inserts it.
// Nothing is irreversible.
#pragma once

#include <array>

#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (14): the 7 joint angles and 7 joint velocities. Action (7):
// joint torques in [-2, 2]. 0.05 s per step (frame skip 5). With
// control = clip(1 - 0.05*a.a, 0, 1), d_goal the distance of the peg's tip to
// the hole's floor and d_start its distance to where it starts outside:
//   insert score = 0.5*[tip in the hole] + 0.25*control + 0.25*clip(1 - d_goal, 0, 1),
//   remove score = 0.8*clip(1 - d_start, 0, 1) + 0.2*control, both in [0, 1].
// The forward reward is the score of the direction's task; the reset reward is
// the other score shifted by -1 into [-1, 0], reset_done when it is above 0.7.
class PegInsertion : public MujocoTask {
 public:
  enum class Direction { insert, remove };

  // The arm's posture with the peg fully inserted, and with the peg out.
  static constexpr std::array<double, 7> kInsertedPosture{0.0, 0.5, 0.0, 0.6, 0.0, 0.4708, 0.0};
  static constexpr std::array<double, 7> kOutPosture{0.0, 0.05, 0.0, 0.45, 0.0, 1.0708, 0.0};
  static constexpr double kHoleHalfWidth = 0.022;
  static constexpr double kHoleDepth = 0.06;

  explicit PegInsertion(Direction direction);

  Direction direction() const { return direction_; }
  // The scores of the current state after `control`, in [0, 1].
  double insert_score(std::span<const double> control) const;
  double remove_score(std::span<const double> control) const;
  // Whether the peg's tip is in the lower half of the hole.
  bool tip_in_hole() const;

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  void place_block();

  Direction direction_;
  int tip_;
  int block_;
  std::array<double, 3> tip_out_{};  // Where the tip is at kOutPosture.
};

// The registered tasks "peg-insertion" and "peg-removal".
EnvSpec peg_insertion_spec();
EnvSpec peg_removal_spec();

}  // namespace lnt
