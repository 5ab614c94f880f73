// lnt.evaluate, lnt.export and lnt.sweep: a run folder's (or a policy's) deployed evaluation beside the idle
// policy's on the same episodes, a run folder's ONNX export, and a sweep's runs made one after the other in
// this process with its table. lnt/__init__.py adds the interval and the typed results.
#include <sstream>

#include <lnt/deploy/export.hpp>
#include <lnt/run/baseline.hpp>
#include <lnt/run/folder_lock.hpp>
#include <lnt/run/folders.hpp>
#include <lnt/run/run_summary.hpp>
#include <lnt/run/trained_run.hpp>
#include <lnt/sweep/run_job.hpp>
#include <lnt/sweep/sweep_plan.hpp>
#include <lnt/sweep/sweep_report.hpp>

#include "module.hpp"

namespace lnt::python {

namespace {

py::dict evaluation_dict(const EvalResult& r, const std::vector<double>& returns) {
  py::dict d;
  d["episodes"] = r.episodes;
  d["mean_return"] = r.mean_return;
  d["success_rate"] = r.success_rate;
  d["irreversible_rate"] = r.irreversible_rate;
  d["returns"] = returns;
  return d;
}

// The deployed evaluation of `policy` on `env` and the idle policy's on the same episodes.
py::tuple evaluate_both(Environment& env, const PolicyFunction& policy, int64_t horizon, int64_t episodes,
                        uint64_t seed) {
  std::vector<double> returns;
  const EvalResult deployed = evaluate(env, policy, horizon, episodes, seed, &returns);
  const EvalResult idle = idle_evaluation(env, horizon, episodes, seed);
  return py::make_tuple(evaluation_dict(deployed, returns), evaluation_dict(idle, {}));
}

// A run folder's forward policy, on the episodes of the run's own deployed evaluations.
py::tuple evaluate_run(const std::string& run_dir, int64_t episodes) {
  TrainedRun run = load_trained_run(run_dir);
  Agent& agent = *run.forward;
  return evaluate_both(
      *run.env, [&agent](std::span<const float> o, Action& a) { agent.act(o, /*explore=*/false, a); },
      run.config.env.horizon, episodes, evaluation_seed(run.config.run.seed));
}

// A Python policy (observation -> action) on a registered environment.
py::tuple evaluate_policy(const py::object& policy, const std::string& env_name, int64_t horizon, int64_t episodes,
                          uint64_t seed) {
  EnvConfig config = EnvConfig::named(env_name);
  const EnvSpec& spec = EnvRegistry::global().get(env_name);
  const std::unique_ptr<Environment> env = make_environment(config);
  const Space space = env->action_space();
  return evaluate_both(
      *env,
      [&](std::span<const float> o, Action& a) { guarded([&] { read_action(space, policy(float_array(o)), a); }); },
      horizon > 0 ? horizon : spec.default_horizon, episodes, seed);
}

// Every planned run of the sweep, one after the other (a finished one kept, a stopped one resumed), then its
// report; returns (out folder, what the report printed). It takes no Python object: it runs without the GIL.
std::pair<std::string, std::string> run_sweep(const SweepRequest& request, bool overwrite, bool progress) {
  Sweep sweep = describe_sweep(request);
  plan_sweep(sweep, request.overrides);
  std::error_code ec;
  std::filesystem::create_directories(sweep.out, ec);
  if (ec) throw UserError("cannot create '" + sweep.out.string() + "': " + ec.message());
  const FolderLock lock(sweep.out, "lnt.sweep");  // one sweep at a time in an out folder
  check_plan_folder(sweep, overwrite);
  const std::vector<RunJob> jobs = plan_jobs(sweep.runs, sweep.out, overwrite);
  write_plan(sweep, request, "python");
  std::vector<int> exit_codes;
  for (const RunJob& job : jobs) {
    if (job.start == RunJob::Start::finished) {
      exit_codes.push_back(0);
      continue;
    }
    RunOptions options;
    options.progress = progress;
    options.plots = false;
    const RunAttempt& attempt = job.attempts.front();
    options.overwrite = attempt.overwrite;
    const RunResult result = attempt.resume.empty() ? train_run(load_config(attempt.config, attempt.overrides), options)
                                                    : resume_run(attempt.resume, attempt.overrides, options);
    if (result.environment_failure) std::rethrow_exception(result.environment_failure);
    exit_codes.push_back(result.ok ? 0 : 1);
  }
  std::ostringstream printed;  // what lnt sweep prints: the table, its files, the plot script's lines
  ReportOptions report;
  report.exit_codes = &exit_codes;
  report_sweep(sweep, printed, report);
  return {sweep.out.string(), printed.str()};
}

}  // namespace

void bind_tools(py::module_& m) {
  m.def("evaluate_run", &evaluate_run, py::arg("run_dir"), py::arg("episodes"));
  m.def("evaluate_policy", &evaluate_policy, py::arg("policy"), py::arg("env"), py::arg("horizon"), py::arg("episodes"),
        py::arg("seed"));
  m.def(
      "export_run",
      [](const std::string& run_dir, const std::string& out) {
        std::vector<std::string> files;
        for (const auto& f :
             export_run(run_dir, out.empty() ? RunFolder(run_dir).exported() : std::filesystem::path(out)))
          files.push_back(f.string());
        return files;
      },
      py::arg("run_dir"), py::arg("out"));
  m.def(
      "sweep",
      [](const std::vector<std::string>& configs, const std::vector<std::string>& overrides,
         const std::vector<std::string>& grid, int seeds, const std::string& tier, const std::string& out,
         bool overwrite, bool progress) {
        SweepRequest request;
        request.configs = configs;
        request.overrides = overrides;
        request.grid = grid;
        request.seeds = seeds;
        request.tier = tier;
        request.out = out;
        py::gil_scoped_release release;  // a Python environment takes the GIL for each call
        return run_sweep(request, overwrite, progress);
      },
      py::arg("configs"), py::arg("overrides"), py::arg("grid"), py::arg("seeds"), py::arg("tier"), py::arg("out"),
      py::arg("overwrite"), py::arg("progress"));
}

}  // namespace lnt::python
