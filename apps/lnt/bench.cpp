// `lnt bench`: learner throughput on synthetic transitions of a fixed shape
// (obs 17, act 6 by default), one agent and two agents learning at once, the
// machine's single-thread matrix-multiply ceiling, and, with --python, the
// PyTorch reference of the same SAC update measured in the same run.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>

#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lnt/agents/agent_registry.hpp"
#include "lnt/agents/sac.hpp"
#include "lnt/agents/td3.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/run.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/trainer/update_worker.hpp"
#include "subcommand.hpp"

namespace lnt::cli {
namespace {

// An agent of `algo` with its replay buffer filled with random transitions.
std::unique_ptr<Agent> filled_agent(const std::string& algo, const BenchOptions& o, int64_t batch, uint64_t seed) {
  AgentConfig config = AgentConfig::of(algo, AgentRole::forward);
  ActorCriticConfig& b = algo == "sac" ? config.settings_as<SacConfig>().base : config.settings_as<Td3Config>().base;
  b.hidden = o.hidden;
  b.replay.batch_size = batch;
  b.replay.buffer_size = 10000;
  b.replay.learning_starts = batch;
  const Space obs = Space::box(o.observations, -1.0f, 1.0f), act = Space::box(o.actions, -1.0f, 1.0f);
  auto agent = make_agent(config, obs, act, seed, "bench");
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  std::vector<float> s(o.observations), next(o.observations);
  Action a = Action::for_space(act);
  for (int i = 0; i < 10000; ++i) {
    for (auto& x : s) x = normal(rng);
    for (auto& x : next) x = normal(rng);
    for (auto& x : a.values) x = std::tanh(normal(rng));
    agent->observe({s, a, normal(rng), next, false});
  }
  return agent;
}

// Calls of `step` per second over about `seconds`, after a warm-up.
template <class F>
double rate(F&& step, double seconds) {
  for (int i = 0; i < 10; ++i) step();
  int64_t n = 0;
  const auto start = Clock::now();
  while (seconds_since(start) < seconds) {
    step();
    ++n;
  }
  return n / seconds_since(start);
}

}  // namespace

std::ostream& bench_text_stream(const BenchOptions& o) { return o.json_out == "-" ? std::cerr : std::cout; }

void write_bench_report(const nlohmann::json& report, const std::string& path) {
  if (path == "-") {
    std::cout << report.dump(2) << "\n";
  } else if (!path.empty()) {
    std::ofstream file(path);
    file << report.dump(2) << "\n";
    if (!file) throw UserError("bench: could not write " + path);
    std::cout << "wrote " << path << "\n";
  }
}

double gemm_rate(double seconds) {
  const torch::Tensor x = torch::randn({256, 256}), w = torch::randn({256, 256});
  torch::Tensor y = torch::empty({256, 256});
  return rate([&] { torch::mm_out(y, x, w); }, seconds) * 2.0 * 256 * 256 * 256;
}

namespace {

// One algorithm at one batch: one agent's updates/s and both agents' at once on two threads, into `row`.
void bench_algorithm(std::ostream& out, const BenchOptions& o, const std::string& name, int64_t batch,
                     nlohmann::json& row) {
  auto forward = filled_agent(name, o, batch, 1);
  auto reset = filled_agent(name, o, batch, 2);
  const double one = rate([&] { forward->update(); }, o.seconds);
  UpdateWorker worker;
  const double two = rate(
      [&] {
        worker.start(*reset);
        forward->update();
        worker.wait();
      },
      o.seconds);
  row[name + "_updates_per_second"] = one;
  row[name + "_update_flops"] = update_flops_of(*forward);
  row["lnt_" + name + "_steps_per_second"] = two;
  out << "batch " << std::setw(3) << batch << "  " << name << ": " << std::setw(7) << one
      << " updates/s (one agent) | LNT, both agents updating every step on two threads: " << std::setw(7) << two
      << " steps/s\n";
}

// The PyTorch reference of the same SAC update at `batch`, one thread against one, into `row`.
void bench_python_reference(std::ostream& out, const BenchOptions& o, int64_t batch, nlohmann::json& row) {
  const auto script = plot_script_path().parent_path() / "sac_reference.py";
  // one thread against one: OpenBLAS would otherwise give the reference a thread pool of its own
  const std::string command = "OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 /usr/bin/python3 '" + script.string() +
                              "' --batch " + std::to_string(batch) + " --obs " + std::to_string(o.observations) +
                              " --act " + std::to_string(o.actions) + " --seconds " + std::to_string(o.seconds);
  FILE* pipe = popen(command.c_str(), "r");
  std::string reply;
  char buffer[512];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) reply += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  const auto parsed = nlohmann::json::parse(reply, nullptr, false);
  if (status != 0 || parsed.is_discarded()) {
    out << "           PyTorch reference: failed to run " << script.string() << " (Debian's python3-torch is needed)\n";
    return;
  }
  const double ref = parsed["sac_updates_per_second"].get<double>();
  row["python_sac_updates_per_second"] = ref;
  row["python_torch_threads"] = parsed.value("torch_threads", -1);
  row["python_openblas_threads"] = parsed.value("openblas_threads", -1);
  out << "           threads: lnt " << torch::get_num_threads() << " (libtorch) and " << openblas_threads()
      << " (OpenBLAS); reference " << row["python_torch_threads"] << " and " << row["python_openblas_threads"] << "\n";
  out << "           PyTorch reference SAC: " << ref << " updates/s -> lnt " << std::setprecision(2)
      << row["sac_updates_per_second"].get<double>() / ref << "x; LNT steps/s vs the reference's "
      << "sequential " << std::setprecision(1) << ref / 2 << " (two updates per step): " << std::setprecision(2)
      << row["lnt_sac_steps_per_second"].get<double>() / (ref / 2) << "x\n"
      << std::setprecision(1);
}

}  // namespace

int run_bench(const BenchOptions& o) {
  if (const std::string warning = configure_runtime(); !warning.empty()) std::cerr << warning << "\n";
  std::ostream& out = bench_text_stream(o);
  out << std::fixed << std::setprecision(1) << "lnt bench: obs " << o.observations << ", act " << o.actions
      << ", hidden";
  for (auto h : o.hidden) out << " " << h;
  out << ", one intra-op thread, BLAS " << describe_blas() << ", " << o.seconds << " s per figure\n\n";

  // the single-thread matrix-multiply ceiling, measured as the update is: through libtorch
  const double gemm_per_s = gemm_rate(o.seconds);
  out << "GEMM 256x256x256: " << gemm_per_s / 1e9 << " GFLOP/s\n\n";

  nlohmann::json report{{"observations", o.observations},
                        {"actions", o.actions},
                        {"hidden", o.hidden},
                        {"threads", 1},
                        {"blas", describe_blas()},
                        {"seconds_per_figure", o.seconds},
                        {"gemm_flops_per_second", gemm_per_s},
                        {"batches", nlohmann::json::array()}};
  for (int64_t batch : {int64_t{256}, int64_t{64}}) {
    nlohmann::json row{{"batch", batch}};
    for (const std::string algo : {"sac", "td3"}) bench_algorithm(out, o, algo, batch, row);
    // share of the GEMM ceiling one SAC update reaches (its FLOPs: SacAgent::update_flops)
    const double sac_flops = row["sac_update_flops"].get<double>();
    const double fraction = row["sac_updates_per_second"].get<double>() * sac_flops / gemm_per_s;
    row["sac_fraction_of_gemm_ceiling"] = fraction;
    out << "           SAC update: " << sac_flops / 1e6 << " MFLOP, " << 100.0 * fraction << "% of the GEMM ceiling\n";
    if (o.python) bench_python_reference(out, o, batch, row);
    out << "\n";
    report["batches"].push_back(row);
  }
  write_bench_report(report, o.json_out);
  return 0;
}

namespace {

class BenchCommand : public Subcommand {
 public:
  explicit BenchCommand(CLI::App& app)
      : Subcommand(
            app.add_subcommand("bench", "learner throughput: SAC and TD3 updates/s, both agents at once, GEMM")) {
    command_->add_option("--obs", o_.observations, "observation size")->check(CLI::Range(int64_t{1}, int64_t{4096}));
    command_->add_option("--act", o_.actions, "action size")->check(CLI::Range(int64_t{1}, int64_t{256}));
    command_->add_option("--seconds", o_.seconds, "seconds per figure")->check(CLI::Range(0.1, 600.0));
    command_->add_flag("--python", o_.python, "also time the PyTorch reference (needs python3-torch)");
    command_->add_option("--hidden", o_.hidden, "hidden widths of actor and critics (e.g. 64,64)")
        ->delimiter(',')
        ->check(CLI::Range(int64_t{1}, int64_t{4096}));
    command_->add_option("--json", o_.json_out,
                         "write the figures to this file (-: JSON on stdout, the lines on stderr)");
    command_->add_flag("--mujoco", o_.mujoco, "instead: MuJoCo tasks' simulation speed vs mujoco-testspeed");
    command_->add_option("--loop", o_.loop, "instead: time this config's training loop after its warm-up");
    command_->add_option("overrides", o_.overrides, "section.key=value overrides of the --loop config");
  }
  int run() override {
    if (!o_.loop.empty()) return run_loop_bench(o_);
    return o_.mujoco ? run_mujoco_bench(o_) : run_bench(o_);
  }

 private:
  BenchOptions o_;
};

}  // namespace

std::unique_ptr<Subcommand> add_bench(CLI::App& app) { return std::make_unique<BenchCommand>(app); }

}  // namespace lnt::cli
