// peg-insertion: a 7-joint arm and a block with a square hole. Two directions
// of the same system, for the curriculum experiment: `insert` starts with the
// peg out and inserts it, its reset task removes it again; `remove` starts
// with the peg in the hole and pulls it out, its reset task inserts it.
// Nothing is irreversible.
#pragma once

#include <array>

#include "lnt/core/state_variables.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"

namespace lnt {

// Observation (14): the 7 joint angles and 7 joint velocities. Action (7):
// joint torques in [-2, 2]. 0.05 s per step (frame skip 5). The peg's pose is
// two points, its tip and its tail (6 numbers), as in the paper's code. With
// control = clip(1 - 0.05*a.a, 0, 1), d_goal the distance of those 6 numbers
// to the fully inserted peg's and d_start to the peg's out posture's:
//   insert score = 0.5*[tip in the hole] + 0.25*control + 0.25*clip(1 - d_goal, 0, 1),
//   remove score = 0.8*clip(1 - d_start, 0, 1) + 0.2*control, both in [0, 1].
// The forward reward is the score of the direction's task; the reset reward is
// the other score shifted by -1 into [-1, 0]; reset_done when that score with
// the zero action is above 0.7 (the paper's test): for removal, d_start < 0.375.
// The two postures are 0.5 apart (d6), so the inserted peg is not in the removal's reset set.
class PegInsertion : public MujocoTask, public StateVariables {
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
  // The 6-number distances of the peg (tip and tail) to the inserted peg and to the out posture's.
  double distance_to_goal() const;
  double distance_to_start() const;

  // The phase records' state variables: peg_to_start, peg_to_goal, tip_in_hole.
  const std::vector<std::string>& state_variable_names() const override;
  void state_variables(std::span<double> values) const override;

 protected:
  void place_initial_state(std::mt19937_64& rng) override;
  void write_observation(std::span<float> observation) const override;
  StepResult evaluate(std::span<const double> control) const override;

 private:
  void place_block();

  // The peg's tip and tail in the world, 6 numbers.
  std::array<double, 6> peg_points() const;

  Direction direction_;
  int tip_;
  int tail_;
  int block_;
  std::array<double, 6> peg_out_{};       // Tip and tail at kOutPosture.
  std::array<double, 6> peg_inserted_{};  // Tip and tail at kInsertedPosture.
};

// The registered tasks "peg-insertion" and "peg-removal".
EnvSpec peg_insertion_spec();
EnvSpec peg_removal_spec();

}  // namespace lnt
