// Python callbacks for lnt.train and lnt.resume: a Python object with any of
// on_run_start, on_step, on_evaluation, on_episode, on_checkpoint, on_run_end,
// state and load_state, called as a C++ callback (run/callbacks.hpp) is. Each
// call takes the GIL (a run given no Python callback never does); a method the
// object lacks is never called, so on_step costs nothing unless it is there.
// A call's Python exception ends the run (failed, with its summary) and is
// raised as it was once the run folder is written.
#include "callbacks.hpp"

#include <nlohmann/json.hpp>

namespace lnt::python {

namespace {

// JSON text into Python objects and back (summaries, counters, callback states).
py::object from_json(const nlohmann::json& value) { return py::module_::import("json").attr("loads")(value.dump()); }
nlohmann::json to_json(const py::handle& value) {
  return nlohmann::json::parse(py::module_::import("json").attr("dumps")(value).cast<std::string>());
}

py::dict evaluation_dict(const EvalResult& e) {
  py::dict d;
  d["episodes"] = e.episodes;
  d["mean_return"] = e.mean_return;
  d["success_rate"] = e.success_rate;
  d["irreversible_rate"] = e.irreversible_rate;
  return d;
}

py::dict record_dict(const EpisodeRecord& r) {
  py::dict d;
  d["episode"] = r.episode;
  d["forward_steps"] = r.forward_steps;
  d["reset_steps"] = r.reset_steps;
  d["forward_return"] = r.forward_return;
  d["early_abort"] = r.early_abort;
  d["terminated"] = r.terminated;
  d["reset_attempted"] = r.reset_attempted;
  d["reset_succeeded"] = r.reset_succeeded;
  d["hard_reset"] = r.hard_reset;
  d["simulation_failure"] = r.simulation_failure ? py::object(py::str(r.simulation_failure)) : py::none();
  return d;
}

py::dict step_dict(const StepEvent& s) {
  py::dict d;
  d["env_step"] = s.env_step;
  d["episode"] = s.episode;
  d["phase"] = s.phase;
  d["observation"] = float_array(s.observation);
  d["action"] = action_object(*s.action);
  const StepResult& r = *s.result;
  d["reward"] = r.reward;
  d["terminated"] = r.terminated;
  d["info"] = info_dict(r);  // as lnt.make(...).step() gives it
  if (!r.failure) d["next_observation"] = float_array(s.next_observation);
  return d;
}

// What a method returned: None or a true value goes on, anything false stops the run.
bool go_on(const py::object& returned) { return returned.is_none() || py::bool_(returned); }

}  // namespace

PythonCallback::PythonCallback(py::object callback) : callback_(std::move(callback)) {
  name_ = py::str(py::type::handle_of(callback_).attr("__name__"));
  for (const char* method :
       {"on_run_start", "on_step", "on_evaluation", "on_episode", "on_checkpoint", "on_run_end", "state", "load_state"})
    if (py::hasattr(callback_, method)) methods_.insert(method);
}

PythonCallback::~PythonCallback() {
  py::gil_scoped_acquire gil;
  callback_ = py::object();
}

template <class Make>
bool PythonCallback::call(const char* method, RunContext& run, Make&& arguments) const {
  if (!methods_.count(method)) return true;
  py::gil_scoped_acquire gil;
  bool result = true;
  guarded([&] {
    py::object context = py::cast(&run, py::return_value_policy::reference);
    result = go_on(arguments(callback_.attr(method), context));
  });
  return result;
}

void PythonCallback::on_run_start(RunContext& run) {
  call("on_run_start", run, [](const py::object& f, const py::object& c) { return f(c); });
}
bool PythonCallback::on_step(RunContext& run, const StepEvent& step) {
  return call("on_step", run, [&](const py::object& f, const py::object& c) { return f(c, step_dict(step)); });
}
bool PythonCallback::on_evaluation(RunContext& run, const EvalResult& result) {
  return call("on_evaluation", run,
              [&](const py::object& f, const py::object& c) { return f(c, evaluation_dict(result)); });
}
bool PythonCallback::on_episode(RunContext& run, const EpisodeRecord& record) {
  return call("on_episode", run, [&](const py::object& f, const py::object& c) { return f(c, record_dict(record)); });
}
void PythonCallback::on_checkpoint(RunContext& run) {
  call("on_checkpoint", run, [](const py::object& f, const py::object& c) { return f(c); });
}
void PythonCallback::on_run_end(RunContext& run, const RunSummary& summary) {
  call("on_run_end", run,
       [&](const py::object& f, const py::object& c) { return f(c, from_json(nlohmann::json(summary))); });
}

nlohmann::json PythonCallback::state() const {
  if (!methods_.count("state")) return nullptr;
  py::gil_scoped_acquire gil;
  nlohmann::json state;
  guarded([&] { state = to_json(callback_.attr("state")()); });
  return state;
}

void PythonCallback::load_state(const nlohmann::json& state) {
  if (!methods_.count("load_state")) return;
  py::gil_scoped_acquire gil;
  guarded([&] { callback_.attr("load_state")(from_json(state)); });
}

std::vector<std::shared_ptr<Callback>> python_callbacks(const py::list& callbacks) {
  std::vector<std::shared_ptr<Callback>> out;
  for (const py::handle& c : callbacks)
    out.push_back(std::make_shared<PythonCallback>(py::reinterpret_borrow<py::object>(c)));
  return out;
}

void bind_callbacks(py::module_& m) {
  py::class_<RunContext>(m, "RunContext",
                         "What a callback sees of its run, during the call it is given to (do not keep it).")
      .def_property_readonly("folder", [](const RunContext& r) { return r.folder().string(); })
      .def_property_readonly("resumed", &RunContext::resumed)
      .def_property_readonly("env_steps", [](const RunContext& r) { return r.counters().env_steps; })
      .def_property_readonly("episodes", [](const RunContext& r) { return r.counters().episodes; })
      .def_property_readonly("hard_resets", [](const RunContext& r) { return r.counters().hard_resets; })
      .def_property_readonly(
          "counters", [](const RunContext& r) { return from_json(nlohmann::json(r.counters())); },
          "Every counter of the run, as summary.json's counters.")
      .def_property_readonly(
          "evaluation",
          [](const RunContext& r) -> py::object {
            return r.evaluation() ? py::object(evaluation_dict(*r.evaluation())) : py::none();
          },
          "The deployed evaluation after this episode, if one ran.")
      .def("request_checkpoint", &RunContext::request_checkpoint,
           "A checkpoint after this episode's calls (on_checkpoint follows).");
}

}  // namespace lnt::python
