// Python environments in lnt: a Python object with the Gymnasium API as an lnt::Environment (every call takes
// the GIL), registered by lnt.register_env or imported from a config's env.python ("package.module:Factory",
// its keyword arguments the environment's parameters). The Python module and the lnt binary's embedded
// interpreter share it.
#include <cmath>
#include <limits>

#include "module.hpp"

namespace lnt::python {

std::optional<py::error_already_set>& kept_python_error() {
  // never destroyed: it must not release a Python object after the interpreter is gone
  static auto* kept = new std::optional<py::error_already_set>();
  return *kept;
}

Space space_from_python(const py::handle& space, const std::string& what) {
  if (py::hasattr(space, "n")) return Space::discrete(space.attr("n").cast<int64_t>());
  if (!py::hasattr(space, "low") || !py::hasattr(space, "high"))
    throw UserError(what + " is neither Discrete (n) nor Box (low, high)");
  auto flat = [](const py::handle& v) {
    return py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(v).cast<std::vector<float>>();
  };
  return Space::box(flat(space.attr("low").attr("flatten")()), flat(space.attr("high").attr("flatten")()));
}

namespace {

// A Python object with the Gymnasium API, as an lnt::Environment. Every call takes the GIL;
// a Python exception is kept (python_error()) and stops the run.
class PythonEnv : public Environment {
 public:
  PythonEnv(std::string name, py::object env) : name_(std::move(name)), env_(std::move(env)) {
    observation_space_ = space_from_python(env_.attr("observation_space"), name_ + ".observation_space");
    action_space_ = space_from_python(env_.attr("action_space"), name_ + ".action_space");
  }
  ~PythonEnv() override {
    py::gil_scoped_acquire gil;
    env_ = py::object();
  }

  const Space& observation_space() const override { return observation_space_; }
  const Space& action_space() const override { return action_space_; }

  void reset(uint64_t seed, std::span<float> observation) override {
    py::gil_scoped_acquire gil;
    guarded([&] {
      py::object result = env_.attr("reset")(py::arg("seed") = seed);
      copy_observation(py::tuple(result)[0], observation);
    });
  }

  StepResult step(const Action& action, std::span<float> observation) override {
    py::gil_scoped_acquire gil;
    StepResult r;
    guarded([&] {
      py::tuple out(env_.attr("step")(action_object(action)));
      if (out.size() != 5)
        throw UserError(name_ + ".step must return (observation, reward, terminated, truncated, info)");
      copy_observation(out[0], observation);
      r.reward = out[1].cast<double>();
      r.terminated = out[2].cast<bool>();
      py::dict info = out[4].cast<py::dict>();
      if (!info.contains("reset_reward"))
        throw UserError("environment '" + name_ + "': the info of step() has no 'reset_reward'");
      r.reset_reward = info["reset_reward"].cast<double>();
      if (info.contains("reset_done")) r.reset_done = info["reset_done"].cast<bool>();
      if (info.contains("irreversible")) r.irreversible = info["irreversible"].cast<bool>();
      if (info.contains("cost")) r.cost = info["cost"].cast<double>();
      if (info.contains("success")) r.success = info["success"].cast<bool>();
    });
    return r;
  }

  std::vector<double> save_state() const override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(env_, "get_state")) return {};
    std::vector<double> state;
    guarded([&] { state = env_.attr("get_state")().cast<std::vector<double>>(); });
    return state;
  }
  void load_state(const std::vector<double>& state) override {
    py::gil_scoped_acquire gil;
    if (!py::hasattr(env_, "set_state")) return;
    guarded([&] { env_.attr("set_state")(state); });
  }

 private:
  void copy_observation(const py::handle& value, std::span<float> observation) const {
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a) PyErr_Clear();  // not numbers: said below, in lnt's words
    if (!a || a.size() != static_cast<py::ssize_t>(observation.size()))
      throw UserError("environment '" + name_ + "': an observation must have " + std::to_string(observation.size()) +
                      " numbers");
    std::copy_n(a.data(), observation.size(), observation.begin());
  }

  std::string name_;
  py::object env_;
  Space observation_space_, action_space_;
};

}  // namespace

void register_env(const std::string& name, py::object factory, int64_t horizon, py::list reset_rewards,
                  const std::string& description, bool starts_in_reset_set, std::vector<EnvParameter> parameters) {
  EnvSpec spec;
  spec.name = name;
  spec.description = description.empty() ? "a Python environment" : description;
  spec.tags = {"python"};
  spec.default_horizon = horizon;
  spec.starts_in_reset_set = starts_in_reset_set;
  spec.parameters = parameters;
  if (!reset_rewards.empty()) {
    spec.reset_rewards.clear();
    for (const auto& r : reset_rewards) {
      py::tuple t = r.cast<py::tuple>();
      spec.reset_rewards.push_back({t[0].cast<std::string>(), t[1].cast<double>(), t[2].cast<double>()});
    }
  }
  // kept for the life of the process: the registry outlives the interpreter, and must not
  // release a Python object after it
  PyObject* made = factory.release().ptr();
  spec.make = [name, made, parameters](const EnvConfig& config) -> std::unique_ptr<Environment> {
    py::gil_scoped_acquire gil;
    py::object env;
    guarded([&] {
      py::dict kwargs;  // the factory's keyword arguments, as [env] gives them
      for (const EnvParameter& p : parameters) {
        const double v = config.parameter(p.name);
        if (p.type == EnvParameter::Type::boolean)
          kwargs[p.name.c_str()] = v != 0.0;
        else if (p.type == EnvParameter::Type::integer)
          kwargs[p.name.c_str()] = static_cast<int64_t>(v);
        else
          kwargs[p.name.c_str()] = v;
      }
      env = py::reinterpret_borrow<py::object>(made)(**kwargs);
    });
    return std::make_unique<PythonEnv>(name, env);
  };
  EnvRegistry::global().add(std::move(spec));
}

namespace {

// The factory's keyword arguments with a bool, int or float default: the environment's parameters.
std::vector<EnvParameter> keyword_parameters(const py::object& factory, const std::string& path) {
  std::vector<EnvParameter> parameters;
  py::object signature;
  try {
    signature = py::module_::import("inspect").attr("signature")(factory);
  } catch (py::error_already_set&) {
    return parameters;  // a callable without a signature (a builtin): no parameters
  }
  const py::object empty = py::module_::import("inspect").attr("Parameter").attr("empty");
  for (const auto& item : signature.attr("parameters").attr("values")()) {
    const py::object p = py::reinterpret_borrow<py::object>(item);
    const py::object value = p.attr("default");
    if (value.is(empty)) continue;
    EnvParameter parameter;
    parameter.name = p.attr("name").cast<std::string>();
    parameter.doc = "keyword argument of " + path;
    const double inf = std::numeric_limits<double>::infinity();
    parameter.range = RealRange{-inf, inf};
    if (py::isinstance<py::bool_>(value)) {
      parameter.type = EnvParameter::Type::boolean;
      parameter.value = value.cast<bool>() ? 1.0 : 0.0;
    } else if (py::isinstance<py::int_>(value)) {
      parameter.type = EnvParameter::Type::integer;
      parameter.value = value.cast<double>();
      parameter.range = RealRange{-9007199254740992.0, 9007199254740992.0};  // the integers a double holds
    } else if (py::isinstance<py::float_>(value)) {
      parameter.type = EnvParameter::Type::number;
      parameter.value = value.cast<double>();
    } else {
      continue;  // other defaults stay the factory's
    }
    parameters.push_back(parameter);
  }
  return parameters;
}

}  // namespace

void import_python_env(const std::string& path) {
  py::gil_scoped_acquire gil;
  const size_t colon = path.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == path.size())
    throw ConfigError("env.python = \"" + path + "\": give it as \"package.module:Factory\"");
  py::object factory;
  try {
    factory = py::module_::import(path.substr(0, colon).c_str());
    for (size_t at = colon + 1; at <= path.size();) {  // Factory, or Outer.Factory
      const size_t dot = std::min(path.find('.', at), path.size());
      factory = factory.attr(path.substr(at, dot - at).c_str());
      at = dot + 1;
    }
  } catch (py::error_already_set& e) {
    throw UserError("env.python = \"" + path + "\": " + e.what());
  }
  if (!py::hasattr(factory, "horizon"))
    throw UserError("env.python = \"" + path + "\": the factory has no attribute horizon (the task's T)");
  py::list reset_rewards;
  if (py::hasattr(factory, "reset_rewards")) reset_rewards = py::list(factory.attr("reset_rewards"));
  std::string description = "a Python environment (" + path + ")";
  if (py::hasattr(factory, "description")) description = factory.attr("description").cast<std::string>();
  const bool starts = !py::hasattr(factory, "starts_in_reset_set") || factory.attr("starts_in_reset_set").cast<bool>();
  register_env(path, factory, factory.attr("horizon").cast<int64_t>(), reset_rewards, description, starts,
               keyword_parameters(factory, path));
}

}  // namespace lnt::python
