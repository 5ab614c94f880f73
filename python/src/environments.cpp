// lnt's environments for Python (the Gymnasium API's numbers, which
// lnt/__init__.py dresses as spaces and an Env), and Python environments for
// lnt: an adapter that takes the GIL for each call.
#include "module.hpp"

#include <random>

namespace lnt::python {

namespace {

// One of lnt's registered environments, stepped from Python.
class LntEnv {
 public:
  explicit LntEnv(const std::string& name, int64_t horizon) {
    EnvConfig config;
    config.name = name;
    config.horizon = horizon;
    const EnvSpec& spec = check_env_config(config);
    horizon_ = horizon > 0 ? horizon : spec.default_horizon;
    env_ = make_environment(config);
    action_ = Action::for_space(env_->action_space());
    rng_.seed(std::random_device{}());
  }

  py::dict observation_space() const { return space_dict(env_->observation_space()); }
  py::dict action_space() const { return space_dict(env_->action_space()); }
  int64_t horizon() const { return horizon_; }

  py::tuple reset(std::optional<uint64_t> seed) {
    if (seed) rng_.seed(*seed);  // as Gymnasium: a seed starts a new sequence of episodes
    const uint64_t episode_seed = seed ? *seed : rng_();
    py::array_t<float> obs(env_->observation_space().flat_size());
    env_->reset(episode_seed, std::span<float>(obs.mutable_data(), static_cast<size_t>(obs.size())));
    t_ = 0;
    return py::make_tuple(obs, py::dict());
  }

  py::tuple step(const py::handle& action) {
    py::array_t<float> obs(env_->observation_space().flat_size());
    py::tuple rest = step_into(action, obs);
    return py::make_tuple(obs, rest[0], rest[1], rest[2], rest[3]);
  }

  // The step's observation into `out` (a writeable, contiguous float32 array of as many
  // values as an observation: never a converted copy); returns (reward, terminated, truncated, info).
  py::tuple step_into(const py::handle& action, const py::array& out_array) {
    if (!out_array.dtype().is(py::dtype::of<float>()) || !(out_array.flags() & py::array::c_style) ||
        !out_array.writeable())
      throw py::value_error("step_into: out must be a writeable, C-contiguous float32 array");
    auto out = py::array_t<float>::ensure(out_array);
    if (out.size() != env_->observation_space().flat_size())
      throw py::value_error("step_into: out has " + std::to_string(out.size()) + " values; an observation has " +
                            std::to_string(env_->observation_space().flat_size()));
    read_action(env_->action_space(), action, action_);
    const StepResult r = env_->step(action_, std::span<float>(out.mutable_data(), static_cast<size_t>(out.size())));
    ++t_;
    const bool truncated = !r.terminated && (t_ >= horizon_ || r.failure);
    return py::make_tuple(r.reward, r.terminated, truncated, info_dict(r));
  }

 private:
  std::unique_ptr<Environment> env_;
  Action action_;
  int64_t horizon_ = 0, t_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace

py::dict space_dict(const Space& s) {
  py::dict d;
  if (s.is_discrete()) {
    d["kind"] = "discrete";
    d["n"] = s.n;
  } else {
    d["kind"] = "box";
    d["low"] = float_array(s.low);
    d["high"] = float_array(s.high);
  }
  return d;
}

py::dict info_dict(const StepResult& r) {
  py::dict info;
  info["reset_reward"] = r.reset_reward;
  info["reset_done"] = r.reset_done;
  info["irreversible"] = r.irreversible;
  info["cost"] = r.cost;
  info["success"] = r.success;
  if (r.failure) info["simulation_failure"] = r.failure;
  return info;
}

void read_action(const Space& space, const py::handle& value, Action& action) {
  if (space.is_discrete()) {
    // an integer (Python's or numpy's): PyNumber_Index refuses 1.7 and "3"
    py::object as_index = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!as_index) {
      PyErr_Clear();
      throw py::value_error("the action must be an integer in [0, " + std::to_string(space.n) + ")");
    }
    const int64_t index = as_index.cast<int64_t>();
    if (index < 0 || index >= space.n)
      throw py::value_error("the action " + std::to_string(index) + " is not in [0, " + std::to_string(space.n) + ")");
    action.index = index;
    return;
  }
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) PyErr_Clear();
  if (!a || a.ndim() != 1 || a.size() != space.flat_size())
    throw py::value_error("the action must have shape (" + std::to_string(space.flat_size()) + ",)");
  std::copy_n(a.data(), a.size(), action.values.begin());
}

// The C++ loop's trajectory of `name` from reset(seed) under `actions` (one row each):
// (observations [T + 1, obs], rewards [T], reset rewards [T]), for comparing lnt.make's.
py::tuple cpp_rollout(const std::string& name, uint64_t seed,
                      py::array_t<float, py::array::c_style | py::array::forcecast> actions) {
  EnvConfig config;
  config.name = name;
  check_env_config(config);
  auto env = make_environment(config);
  const Space& space = env->action_space();
  const int64_t width = space.flat_size();
  if (!(space.is_discrete() ? actions.ndim() == 1 : actions.ndim() == 2 && actions.shape(1) == width))
    throw py::value_error("cpp_rollout: actions must be " +
                          (space.is_discrete() ? std::string("[T] indices") : "[T, " + std::to_string(width) + "]"));
  const int64_t steps = actions.shape(0);
  const int64_t obs_size = env->observation_space().flat_size();
  py::array_t<float> observations({steps + 1, obs_size});
  py::array_t<double> rewards(steps), reset_rewards(steps);
  float* o = observations.mutable_data();
  env->reset(seed, std::span<float>(o, static_cast<size_t>(obs_size)));
  Action action = Action::for_space(space);
  for (int64_t t = 0; t < steps; ++t) {
    const float* a = actions.data() + t * (space.is_discrete() ? 1 : width);
    if (space.is_discrete()) {
      action.index = static_cast<int64_t>(a[0]);
      if (action.index < 0 || action.index >= space.n) throw py::value_error("cpp_rollout: an action is out of range");
    } else
      std::copy_n(a, width, action.values.begin());
    const StepResult r = env->step(action, std::span<float>(o + (t + 1) * obs_size, static_cast<size_t>(obs_size)));
    rewards.mutable_data()[t] = r.reward;
    reset_rewards.mutable_data()[t] = r.reset_reward;
  }
  return py::make_tuple(observations, rewards, reset_rewards);
}

void bind_environments(py::module_& m) {
  m.def("cpp_rollout", &cpp_rollout, py::arg("name"), py::arg("seed"), py::arg("actions"));
  py::class_<LntEnv>(m, "LntEnv")
      .def(py::init<const std::string&, int64_t>(), py::arg("name"), py::arg("horizon") = 0)
      .def("observation_space", &LntEnv::observation_space)
      .def("action_space", &LntEnv::action_space)
      .def("horizon", &LntEnv::horizon)
      .def("reset", &LntEnv::reset, py::arg("seed") = py::none())
      .def("step", &LntEnv::step, py::arg("action"))
      .def("step_into", &LntEnv::step_into, py::arg("action"), py::arg("out"));
  m.def(
      "register_env",
      [](const std::string& name, py::object factory, int64_t horizon, py::list reset_rewards,
         const std::string& description, bool starts_in_reset_set) {
        register_env(name, std::move(factory), horizon, std::move(reset_rewards), description, starts_in_reset_set);
      },
      py::arg("name"), py::arg("factory"), py::arg("horizon"), py::arg("reset_rewards"), py::arg("description"),
      py::arg("starts_in_reset_set"));
  m.def("env_names", [] { return EnvRegistry::global().names(); });
}

}  // namespace lnt::python
