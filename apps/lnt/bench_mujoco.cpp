// `lnt bench --mujoco`: raw simulation speed of every MuJoCo task through its
// lnt wrapper (env steps/s times the frame skip = physics steps/s), next to
// MuJoCo's own mujoco-testspeed on the very same compiled model (saved as .mjb,
// starting from the task's initial state), and a plain mj_step loop in this
// process over the same kind of trajectory. Like testspeed, the measured
// trajectories never reset: one long run from the initial state.
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/mujoco/mujoco_task.hpp"
#include "lnt/envs/registry.hpp"

namespace lnt::cli {
namespace {

// Env steps per second over about `seconds`; actions drawn as testspeed draws
// its controls (normal noise of `noise` standard deviation, clipped to the
// box). `contacts` receives the mean number of contacts per step.
double env_steps_per_second(MujocoTask& env, double noise, double seconds, double& contacts) {
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  Action action = Action::for_space(env.action_space());
  const Space& box = env.action_space();
  std::mt19937_64 rng(1);
  std::normal_distribution<float> normal(0.0f, static_cast<float>(noise));
  env.reset(0, obs);
  int64_t steps = 0;
  double contact_sum = 0.0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    for (int i = 0; i < 100; ++i) {
      for (size_t j = 0; j < action.values.size(); ++j)
        action.values[j] = std::clamp(normal(rng), box.low[j], box.high[j]);
      const StepResult r = env.step(action, obs);
      contact_sum += env.physics().data()->ncon;
      if (r.failure) env.reset(static_cast<uint64_t>(steps), obs);
      ++steps;
    }
    elapsed = seconds_since(start);
  }
  contacts = contact_sum / static_cast<double>(steps);
  return static_cast<double>(steps) / elapsed;
}

// Physics steps per second of a bare mj_step loop from the task's initial state.
double raw_steps_per_second(MujocoTask& env, double noise, double seconds) {
  std::vector<float> obs(static_cast<size_t>(env.observation_space().flat_size()));
  env.reset(0, obs);
  const mjModel* m = env.physics().model();
  mjData* d = env.physics().data();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> normal(0.0, noise);
  int64_t steps = 0;
  const auto start = Clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    for (int i = 0; i < 500; ++i, ++steps) {
      for (int j = 0; j < m->nu; ++j) d->ctrl[j] = normal(rng);
      mj_step(m, d);
    }
    elapsed = seconds_since(start);
  }
  return static_cast<double>(steps) / elapsed;
}

// Steps per second that mujoco-testspeed reports for `model_file`, or a negative value.
double testspeed(const std::string& model_file, int64_t steps, double noise, double& contacts) {
  const std::string command = "/usr/bin/mujoco-testspeed '" + model_file + "' " + std::to_string(steps) + " 1 " +
                              std::to_string(noise) + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return -1.0;
  char line[512];
  double rate = -1.0;
  while (std::fgets(line, sizeof line, pipe))
    if (std::sscanf(line, " Steps per second : %lf", &rate) != 1)
      std::sscanf(line, " Contacts per step : %lf", &contacts);
  pclose(pipe);
  return rate;
}

// mujoco-testspeed's physics steps/s on the task's own model, starting where the task starts (its
// reset state becomes qpos0), saved to `file` for it; `contacts` receives its contacts per step.
double testspeed_of_task(MujocoTask& task, const std::filesystem::path& file, double steps, double noise,
                         double& contacts) {
  std::vector<float> obs(static_cast<size_t>(task.observation_space().flat_size()));
  task.reset(0, obs);
  mjModel* copy = mj_copyModel(nullptr, task.physics().model());
  std::copy(task.physics().data()->qpos, task.physics().data()->qpos + copy->nq, copy->qpos0);
  mj_saveModel(copy, file.c_str(), nullptr, 0);
  mj_deleteModel(copy);
  const double rate = testspeed(file.string(), static_cast<int64_t>(steps), noise, contacts);
  if (!std::getenv("LNT_KEEP_BENCH_MODELS")) std::filesystem::remove(file);
  return rate;
}

}  // namespace

int run_mujoco_bench(const BenchOptions& o) {
  std::ostream& out = bench_text_stream(o);
  const bool have_testspeed = std::filesystem::exists("/usr/bin/mujoco-testspeed");
  if (!have_testspeed) std::cerr << "warning: /usr/bin/mujoco-testspeed is missing (apt install libmujoco-samples)\n";
  const double noise = 0.01;  // testspeed's control noise
  out << std::fixed << std::setprecision(1) << "lnt bench --mujoco: " << o.seconds
      << " s per figure, one thread, control noise " << std::setprecision(2) << noise
      << " (as mujoco-testspeed), physics steps/s\n\n"
      << std::left << std::setw(16) << "task" << std::right << std::setw(6) << "skip" << std::setw(14) << "env steps/s"
      << std::setw(14) << "lnt" << std::setw(14) << "testspeed" << std::setw(12) << "overhead" << std::setw(12)
      << "mj_step" << std::setw(12) << "overhead" << std::setw(18) << "lnt, corner a" << std::setw(12) << "contacts"
      << std::setw(12) << "(testspeed)"
      << "\n";
  nlohmann::json report = nlohmann::json::array();
  const auto dir = std::filesystem::temp_directory_path();
  for (const EnvSpec& spec : EnvRegistry::global().all()) {
    if (!spec.has_tag("mujoco")) continue;
    auto env = spec.make(EnvConfig::named(spec.name));
    auto& task = dynamic_cast<MujocoTask&>(*env);
    double contacts = 0.0, random_contacts = 0.0, reference_contacts = -1.0;
    const double env_rate = env_steps_per_second(task, noise, o.seconds, contacts);
    const double random_rate =  // actions at the corners of the box
        env_steps_per_second(task, 1e9, o.seconds, random_contacts);
    const double raw_rate = raw_steps_per_second(task, noise, o.seconds);
    const double physics_rate = env_rate * task.frame_skip();
    double reference = -1.0;
    if (have_testspeed)
      reference = testspeed_of_task(task, dir / ("lnt-bench-" + spec.name + ".mjb"), physics_rate * o.seconds, noise,
                                    reference_contacts);
    out << std::left << std::setw(16) << spec.name << std::right << std::setw(6) << task.frame_skip()
        << std::setprecision(0) << std::setw(14) << env_rate << std::setw(14) << physics_rate << std::setw(14)
        << reference << std::setw(11) << std::setprecision(1) << 100.0 * (reference / physics_rate - 1.0) << "%"
        << std::setprecision(0) << std::setw(12) << raw_rate << std::setw(11) << std::setprecision(1)
        << 100.0 * (raw_rate / physics_rate - 1.0) << "%" << std::setprecision(0) << std::setw(18)
        << random_rate * task.frame_skip() << std::setprecision(1) << std::setw(12) << contacts << std::setw(12)
        << reference_contacts << "\n";
    report.push_back({{"task", spec.name},
                      {"frame_skip", task.frame_skip()},
                      {"env_steps_per_second", env_rate},
                      {"physics_steps_per_second", physics_rate},
                      {"testspeed_steps_per_second", reference},
                      {"mj_step_loop_steps_per_second", raw_rate},
                      {"contacts_per_env_step", contacts},
                      {"testspeed_contacts_per_step", reference_contacts},
                      {"physics_steps_per_second_random_actions", random_rate * task.frame_skip()}});
  }
  out << "\noverhead: how much faster mujoco-testspeed, or a bare mj_step loop, steps the same model "
         "than lnt's task wrapper does (physics steps/s)\n";
  if (!o.json_out.empty()) {
    write_bench_report(report, o.json_out);
  }
  return 0;
}

}  // namespace lnt::cli
