// lnt.SafetyWrapper's C++ side: an lnt::SafetyWrapper driven from Python with the GIL released while its run
// goes on (a Python environment, the policy and the callbacks take it for each call). lnt/__init__.py gives it
// the Gymnasium API.
#include <lnt/run/safety_wrapper.hpp>

#include <nlohmann/json.hpp>

#include "callbacks.hpp"
#include "module.hpp"

namespace lnt::python {

namespace {

class PySafetyWrapper {
 public:
  PySafetyWrapper(const std::string& config_file, const std::string& config_text,
                  const std::vector<std::string>& overrides, py::object policy, bool overwrite,
                  const std::string& resume, const py::list& callbacks)
      : policy_(std::move(policy)) {
    const ExperimentConfig config =
        config_text.empty() ? load_config(config_file, overrides) : parse_config(config_text, overrides, config_file);
    SafetyWrapperOptions options;
    options.overwrite = overwrite;
    options.resume = resume;
    options.callbacks = python_callbacks(callbacks);
    if (!policy_.is_none())
      options.policy = [this](std::span<const float> observation, Action& action) {
        py::gil_scoped_acquire gil;
        guarded([&] { read_action(wrapper_->action_space(), policy_(float_array(observation)), action); });
      };
    py::gil_scoped_release release;
    wrapper_ = std::make_unique<SafetyWrapper>(config, std::move(options));
    action_ = Action::for_space(wrapper_->action_space());
    observation_.assign(static_cast<size_t>(wrapper_->observation_space().flat_size()), 0.0f);
  }
  ~PySafetyWrapper() {
    py::gil_scoped_release release;  // its run may evaluate the policy once more
    wrapper_.reset();
  }

  py::dict observation_space() const { return space_dict(wrapper_->observation_space()); }
  py::dict action_space() const { return space_dict(wrapper_->action_space()); }

  py::array_t<float> reset() {
    {
      py::gil_scoped_release release;
      wrapper_->reset(0, observation_);
    }
    return float_array(observation_);
  }

  py::tuple step(const py::handle& action) {
    read_action(wrapper_->action_space(), action, action_);
    StepResult r;
    {
      py::gil_scoped_release release;
      r = wrapper_->step(action_, observation_);
    }
    const SafetyStep& s = wrapper_->last_step();
    py::dict info = info_dict(r);
    info["executed"] = s.executed;
    info["early_abort"] = s.early_abort;
    info["teleported"] = s.teleported;
    info["simulation_failure"] = s.simulation_failure;
    info["reset_steps"] = s.reset_steps;
    info["hard_reset"] = s.hard_resets > 0;
    return py::make_tuple(float_array(observation_), r.reward, s.terminated, s.truncated, info);
  }

  std::string counters() const { return nlohmann::json(wrapper_->counters()).dump(); }
  bool ended() const { return wrapper_->ended(); }
  std::string folder() const { return wrapper_->folder().string(); }

  py::tuple close() {
    RunResult result;
    {
      py::gil_scoped_release release;
      result = wrapper_->close();
    }
    return py::make_tuple(result.folder.string(), nlohmann::json(result.summary).dump(), result.ok);
  }

 private:
  py::object policy_;
  std::unique_ptr<SafetyWrapper> wrapper_;
  Action action_;
  std::vector<float> observation_;
};

}  // namespace

void bind_safety_wrapper(py::module_& m) {
  py::class_<PySafetyWrapper>(m, "SafetyWrapper")
      .def(py::init<const std::string&, const std::string&, const std::vector<std::string>&, py::object, bool,
                    const std::string&, const py::list&>(),
           py::arg("config"), py::arg("config_text"), py::arg("overrides"), py::arg("policy"), py::arg("overwrite"),
           py::arg("resume"), py::arg("callbacks"))
      .def("observation_space", &PySafetyWrapper::observation_space)
      .def("action_space", &PySafetyWrapper::action_space)
      .def("reset", &PySafetyWrapper::reset)
      .def("step", &PySafetyWrapper::step, py::arg("action"))
      .def("counters", &PySafetyWrapper::counters)
      .def("ended", &PySafetyWrapper::ended)
      .def("folder", &PySafetyWrapper::folder)
      .def("close", &PySafetyWrapper::close);
}

}  // namespace lnt::python
