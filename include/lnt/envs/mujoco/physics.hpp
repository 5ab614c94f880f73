// The MuJoCo physics layer: owns one model and its data (RAII), steps them
// with a frame skip, saves and restores the complete state, and never resets
// silently. MuJoCo's mj_step resets the data on a bad position, velocity or
// acceleration; Physics::step runs the same pipeline (mj_forward, then the
// Euler or RK4 integrator) with its own checks instead, and reports what went wrong.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lnt/core/mujoco_fwd.hpp"

namespace lnt {

// Why a simulation step could not be trusted; none when it could.
enum class SimulationFailure {
  none,
  bad_position,      // qpos became NaN, infinite or huge.
  bad_velocity,      // qvel became NaN, infinite or huge.
  bad_acceleration,  // qacc became NaN, infinite or huge (an unstable simulation).
  bad_control,       // A control was NaN or huge (MuJoCo would zero it).
  contact_overflow,  // More contacts or constraints than the model has room for.
  singular_inertia,  // A (nearly) singular mass matrix.
};

// A fixed, readable description, e.g. "MuJoCo: bad acceleration (unstable simulation)".
const char* describe(SimulationFailure failure);

class Physics {
 public:
  // Compile a model from MJCF text; `name` is used in error messages.
  // Throws UserError with MuJoCo's message when the model does not compile.
  static Physics from_xml(const std::string& xml, const std::string& name);

  Physics(Physics&&) noexcept;
  Physics& operator=(Physics&&) noexcept;
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;
  ~Physics();

  mjModel* model() { return model_; }
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  // Back to the model's reference configuration (qpos0, zero velocity, time 0).
  void reset();
  // Recompute every derived quantity (positions, contacts, sensors) from the state.
  void forward();
  // Set the controls and advance `frame_skip` timesteps; the first failure
  // stops the step and is returned. After a failure the state is not valid
  // until it is reset or restored.
  SimulationFailure step(std::span<const double> control, int frame_skip);

  // The complete state: time, qpos, qvel, act and the solver's warm start,
  // so a restored simulation continues bit for bit.
  std::vector<double> state() const;
  void set_state(std::span<const double> state);
  size_t state_size() const;

  // Id of a named body, geom or site; throws std::invalid_argument if absent.
  int body(const char* name) const;
  int geom(const char* name) const;
  int site(const char* name) const;

 private:
  Physics(mjModel* model, mjData* data) : model_(model), data_(data) {}
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
};

}  // namespace lnt
