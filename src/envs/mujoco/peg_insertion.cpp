// peg-insertion: placing the block at the inserted posture, observation and
// the insert and remove scores.
#include "lnt/envs/mujoco/peg_insertion.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <vector>

#include "lnt/envs/rewards.hpp"

namespace lnt {

// The MJCF text of peg_insertion.xml, compiled in (cmake/embed_model.cmake).
namespace models {
extern const char* const peg_insertion;
}

namespace {
constexpr double kTipClearance = 0.014;  // Peg radius and 2 mm between the tip and the hole's floor.

double peg_distance(const std::array<double, 6>& a, const std::array<double, 6>& b) {
  double sq = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sq += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sq);
}

const std::vector<double> kNoControl(7, 0.0);
}  // namespace

PegInsertion::PegInsertion(Direction direction)
    : MujocoTask(Physics::from_xml(models::peg_insertion, "peg_insertion"), 5, Space::unbounded_box(14),
                 Space::box(7, -2.0f, 2.0f)),
      direction_(direction),
      tip_(physics().site("peg_tip")),
      tail_(physics().site("peg_tail")),
      block_(physics().body("block")) {
  place_block();
}

void PegInsertion::place_block() {
  // the block goes where the peg is, fully inserted, at the inserted posture:
  // its z axis points back along the peg, its floor just beyond the tip
  mjModel* m = physics().model();
  mjData* d = physics().data();
  const int hand = physics().body("hand");
  std::copy(kOutPosture.begin(), kOutPosture.end(), d->qpos);
  mj_kinematics(m, d);
  peg_out_ = peg_points();
  std::copy(kInsertedPosture.begin(), kInsertedPosture.end(), d->qpos);
  mj_kinematics(m, d);
  peg_inserted_ = peg_points();
  const double* tip = d->site_xpos + 3 * tip_;
  const double u[3] = {d->xmat[9 * hand + 0], d->xmat[9 * hand + 3], d->xmat[9 * hand + 6]};  // the peg's axis
  double z[3] = {-u[0], -u[1], -u[2]};
  double x[3], y[3];
  const double world_y[3] = {0.0, 1.0, 0.0};
  mju_cross(x, world_y, z);
  mju_normalize3(x);
  mju_cross(y, z, x);
  const double rotation[9] = {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
  for (int i = 0; i < 3; ++i) m->body_pos[3 * block_ + i] = tip[i] + kTipClearance * u[i];
  mju_mat2Quat(m->body_quat + 4 * block_, rotation);
  physics().reset();
}

std::array<double, 6> PegInsertion::peg_points() const {
  const double* x = physics().data()->site_xpos;
  return {x[3 * tip_], x[3 * tip_ + 1], x[3 * tip_ + 2], x[3 * tail_], x[3 * tail_ + 1], x[3 * tail_ + 2]};
}

double PegInsertion::distance_to_goal() const { return peg_distance(peg_points(), peg_inserted_); }

double PegInsertion::distance_to_start() const { return peg_distance(peg_points(), peg_out_); }

bool PegInsertion::tip_in_hole() const {
  const mjData* d = physics().data();
  const double* tip = d->site_xpos + 3 * tip_;
  const double* origin = d->xpos + 3 * block_;
  const double* r = d->xmat + 9 * block_;
  double local[3];
  for (int j = 0; j < 3; ++j)  // R^T (tip - origin)
    local[j] = r[j] * (tip[0] - origin[0]) + r[3 + j] * (tip[1] - origin[1]) + r[6 + j] * (tip[2] - origin[2]);
  return std::abs(local[0]) < kHoleHalfWidth && std::abs(local[1]) < kHoleHalfWidth && local[2] > -0.02 &&
         local[2] < 0.5 * kHoleDepth;
}

double PegInsertion::insert_score(std::span<const double> control) const {
  return 0.5 * (tip_in_hole() ? 1.0 : 0.0) + 0.25 * control_reward(control) +
         0.25 * clip(1.0 - distance_to_goal(), 0.0, 1.0);
}

double PegInsertion::remove_score(std::span<const double> control) const {
  return 0.8 * clip(1.0 - distance_to_start(), 0.0, 1.0) + 0.2 * control_reward(control);
}

void PegInsertion::place_initial_state(std::mt19937_64& rng) {
  mjData* d = physics().data();
  const auto& posture = direction_ == Direction::insert ? kOutPosture : kInsertedPosture;
  // inserted, the peg has little room: smaller noise keeps it off the walls
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  const double scale = direction_ == Direction::insert ? 0.01 : 0.002;
  for (int i = 0; i < 7; ++i) d->qpos[i] = posture[static_cast<size_t>(i)] + scale * noise(rng);
}

void PegInsertion::write_observation(std::span<float> o) const { write_joint_state(o, 7, 7); }

StepResult PegInsertion::evaluate(std::span<const double> control) const {
  const double insert = insert_score(control), remove = remove_score(control);
  const bool inserting = direction_ == Direction::insert;
  StepResult r;
  r.reward = inserting ? insert : remove;
  const double reset = inserting ? remove : insert;
  r.reset_reward = reset - 1.0;
  r.reset_done = (inserting ? remove_score(kNoControl) : insert_score(kNoControl)) > 0.7;
  r.success = inserting ? tip_in_hole() : distance_to_start() < 0.05;
  return r;
}

namespace {

EnvSpec peg_spec(std::string name, std::string description, PegInsertion::Direction direction) {
  EnvSpec spec =
      mujoco_task_spec<PegInsertion>(std::move(name), std::move(description), {"manipulation", "curriculum"}, 50);
  spec.make = [direction](const EnvConfig&) -> std::unique_ptr<Environment> {
    return std::make_unique<PegInsertion>(direction);
  };
  // the goal posture: the peg inserted (insertion), or out (removal)
  const auto& goal =
      direction == PegInsertion::Direction::insert ? PegInsertion::kInsertedPosture : PegInsertion::kOutPosture;
  std::vector<Coordinate> posture;
  for (int i = 0; i < 7; ++i) posture.push_back({i, goal[static_cast<size_t>(i)]});
  spec.scripted_goal = scripted_state(posture, {});
  // reset_done tests the score with the zero action (above 0.7); with the
  // action's own control term the reset reward is then above -0.55
  spec.reset_rewards = {ResetRewardSpec{"", -1.0, -0.55}};
  return spec;
}

}  // namespace

EnvSpec peg_insertion_spec() {
  return peg_spec("peg-insertion", "7-joint arm inserting a peg into a hole; the reset task removes it",
                  PegInsertion::Direction::insert);
}

EnvSpec peg_removal_spec() {
  return peg_spec("peg-removal", "the same arm and hole, reversed: remove the peg; the reset task inserts it",
                  PegInsertion::Direction::remove);
}

const std::vector<std::string>& PegInsertion::state_variable_names() const {
  static const std::vector<std::string> names{"peg_to_start", "peg_to_goal", "tip_in_hole"};
  return names;
}

void PegInsertion::state_variables(std::span<double> v) const {
  v[0] = distance_to_start();
  v[1] = distance_to_goal();
  v[2] = tip_in_hole() ? 1.0 : 0.0;
}

}  // namespace lnt
