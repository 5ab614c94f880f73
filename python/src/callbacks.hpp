// A Python object as a run's callback (lnt/run/callbacks.hpp): the adaptor
// lnt.train and lnt.resume put around each of the objects they are given.
#pragma once

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "module.hpp"

namespace lnt::python {

class PythonCallback : public Callback {
 public:
  explicit PythonCallback(py::object callback);  // with the GIL
  ~PythonCallback() override;
  std::string name() const override { return name_; }  // The object's class name.
  void on_run_start(RunContext& run) override;
  bool on_step(RunContext& run, const StepEvent& step) override;
  bool on_evaluation(RunContext& run, const EvalResult& result) override;
  bool on_episode(RunContext& run, const EpisodeRecord& record) override;
  void on_checkpoint(RunContext& run) override;
  void on_run_end(RunContext& run, const RunSummary& summary) override;
  nlohmann::json state() const override;
  void load_state(const nlohmann::json& state) override;

 private:
  // Call `method` with the GIL if the object has it: `arguments(bound method, context)` calls it.
  template <class Make>
  bool call(const char* method, RunContext& run, Make&& arguments) const;

  py::object callback_;
  std::string name_;
  std::set<std::string> methods_;  // Those the object has.
};

// The adaptors of a Python list of callbacks (with the GIL).
std::vector<std::shared_ptr<Callback>> python_callbacks(const py::list& callbacks);

}  // namespace lnt::python
