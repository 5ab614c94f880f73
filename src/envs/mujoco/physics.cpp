// MuJoCo model and data ownership, stepping without silent resets, and state.
#include "lnt/envs/mujoco/physics.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "lnt/core/error.hpp"

namespace lnt {

const char* describe(SimulationFailure failure) {
  switch (failure) {
    case SimulationFailure::none:
      return "none";
    case SimulationFailure::bad_position:
      return "MuJoCo: bad position (NaN or huge qpos)";
    case SimulationFailure::bad_velocity:
      return "MuJoCo: bad velocity (NaN or huge qvel)";
    case SimulationFailure::bad_acceleration:
      return "MuJoCo: bad acceleration (unstable simulation)";
    case SimulationFailure::bad_control:
      return "MuJoCo: bad control (NaN or huge ctrl)";
    case SimulationFailure::contact_overflow:
      return "MuJoCo: contact or constraint buffer full";
    case SimulationFailure::singular_inertia:
      return "MuJoCo: singular inertia matrix";
  }
  return "MuJoCo: unknown failure";
}

namespace {

// MuJoCo's fatal errors become C++ exceptions instead of exit(); its warnings
// are read from mjData's counters, so the printed copy is dropped.
[[noreturn]] void throw_mujoco_error(const char* message) {
  throw NumericalError(std::string("MuJoCo error: ") + message);
}
void ignore_mujoco_warning(const char*) {}

void install_handlers() {
  static const bool installed = [] {
    if (!mju_user_error) mju_user_error = throw_mujoco_error;
    if (!mju_user_warning) mju_user_warning = ignore_mujoco_warning;
    return true;
  }();
  (void)installed;
}

bool bad(const mjtNum* values, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(values[i]) || std::abs(values[i]) > mjMAXVAL) return true;
  return false;
}

}  // namespace

Physics Physics::from_xml(const std::string& xml, const std::string& name) {
  install_handlers();
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file = name + ".xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    throw UserError("model " + name + ": cannot hold it in memory");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file.c_str())], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* model = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model) throw UserError("model " + name + " does not compile: " + error);
  if (model->opt.integrator != mjINT_EULER && model->opt.integrator != mjINT_RK4) {
    mj_deleteModel(model);
    throw UserError("model " + name + ": only the Euler and RK4 integrators are supported");
  }
  mjData* data = mj_makeData(model);
  if (!data) {
    mj_deleteModel(model);
    throw UserError("model " + name + ": cannot allocate its data");
  }
  Physics physics(model, data);
  physics.forward();
  return physics;
}

Physics::Physics(Physics&& other) noexcept : model_(other.model_), data_(other.data_) {
  other.model_ = nullptr;
  other.data_ = nullptr;
}

Physics& Physics::operator=(Physics&& other) noexcept {
  if (this != &other) {
    this->~Physics();
    model_ = other.model_;
    data_ = other.data_;
    other.model_ = nullptr;
    other.data_ = nullptr;
  }
  return *this;
}

Physics::~Physics() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void Physics::reset() {
  mj_resetData(model_, data_);
  mj_forward(model_, data_);
}

void Physics::forward() { mj_forward(model_, data_); }

SimulationFailure Physics::step(std::span<const double> control, int frame_skip) {
  const int nu = model_->nu;
  for (int i = 0; i < nu; ++i) data_->ctrl[i] = i < static_cast<int>(control.size()) ? control[i] : 0.0;
  if (bad(data_->ctrl, nu)) return SimulationFailure::bad_control;
  for (int s = 0; s < frame_skip; ++s) {
    // mj_step's pipeline for the Euler and RK4 integrators, with checks that
    // report instead of resetting the data
    if (bad(data_->qpos, model_->nq)) return SimulationFailure::bad_position;
    if (bad(data_->qvel, model_->nv)) return SimulationFailure::bad_velocity;
    const int contacts_full = data_->warning[mjWARN_CONTACTFULL].number;
    const int constraints_full = data_->warning[mjWARN_CNSTRFULL].number;
    const int inertia = data_->warning[mjWARN_INERTIA].number;
    mj_forward(model_, data_);
    if (data_->warning[mjWARN_CONTACTFULL].number != contacts_full ||
        data_->warning[mjWARN_CNSTRFULL].number != constraints_full)
      return SimulationFailure::contact_overflow;
    if (data_->warning[mjWARN_INERTIA].number != inertia) return SimulationFailure::singular_inertia;
    if (bad(data_->qacc, model_->nv)) return SimulationFailure::bad_acceleration;
    if (model_->opt.integrator == mjINT_RK4)
      mj_RungeKutta(model_, data_, 4);
    else
      mj_Euler(model_, data_);
  }
  if (bad(data_->qpos, model_->nq)) return SimulationFailure::bad_position;
  if (bad(data_->qvel, model_->nv)) return SimulationFailure::bad_velocity;
  mj_kinematics(model_, data_);  // positions and frames of the new state, for observations and rewards
  return SimulationFailure::none;
}

size_t Physics::state_size() const { return static_cast<size_t>(1 + model_->nq + 2 * model_->nv + model_->na); }

std::vector<double> Physics::state() const {
  std::vector<double> s;
  s.reserve(state_size());
  s.push_back(data_->time);
  s.insert(s.end(), data_->qpos, data_->qpos + model_->nq);
  s.insert(s.end(), data_->qvel, data_->qvel + model_->nv);
  s.insert(s.end(), data_->act, data_->act + model_->na);
  s.insert(s.end(), data_->qacc_warmstart, data_->qacc_warmstart + model_->nv);
  return s;
}

void Physics::set_state(std::span<const double> s) {
  if (s.size() != state_size())
    throw std::invalid_argument("Physics::set_state: expected " + std::to_string(state_size()) + " values, got " +
                                std::to_string(s.size()));
  const double* p = s.data();
  data_->time = *p++;
  std::copy(p, p + model_->nq, data_->qpos), p += model_->nq;
  std::copy(p, p + model_->nv, data_->qvel), p += model_->nv;
  std::copy(p, p + model_->na, data_->act), p += model_->na;
  mj_forward(model_, data_);
  std::copy(p, p + model_->nv, data_->qacc_warmstart);  // after mj_forward, which may overwrite it
}

namespace {
int find_id(const mjModel* m, int type, const char* kind, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::invalid_argument(std::string("Physics: no ") + kind + " named '" + name + "'");
  return id;
}
}  // namespace

int Physics::body(const char* name) const { return find_id(model_, mjOBJ_BODY, "body", name); }
int Physics::geom(const char* name) const { return find_id(model_, mjOBJ_GEOM, "geom", name); }
int Physics::site(const char* name) const { return find_id(model_, mjOBJ_SITE, "site", name); }

}  // namespace lnt
