// `lnt bench --loop CONFIG`: the real training loop of a config, both agents
// (and the failure critic, if enabled) with its K, batches and threads, timed
// after its warm-up against the matrix multiply ceiling of the cores it uses,
// with where a step's time goes.
#include <algorithm>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "commands.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/experiment/runtime.hpp"
#include "lnt/experiment/session.hpp"

namespace lnt::cli {

namespace {

std::string describe_agent(const std::string& algo, const Agent& agent) {
  std::ostringstream s;
  s << algo << " K=" << agent.ensemble_size() << " (" << std::fixed << std::setprecision(1)
    << agent.update_flops() / 1e6 << " MFLOP per update)";
  return s.str();
}

}  // namespace

int run_loop_bench(const BenchOptions& o) {
  std::ostream& out = bench_text_stream(o);
  if (const std::string warning = configure_runtime(); !warning.empty()) std::cerr << warning << "\n";
  ExperimentConfig config = load_config(o.loop, o.overrides);
  Session session(config);
  Trainer& trainer = *session.trainer;
  const TrainerConfig& t = session.trainer_config;
  const bool two_threads = t.parallel_updates;
  const int threads = two_threads ? 2 : 1;
  out << std::fixed << std::setprecision(1) << "lnt bench --loop " << o.loop << ": " << config.env.name
            << ", mode " << to_string(t.mode) << ", forward " << describe_agent(config.forward.algo, *session.forward);
  if (session.reset) out << ", reset " << describe_agent(config.reset.algo, *session.reset);
  // FLOPs of one update of each learner (0 for one the config does not have)
  const double forward_per_update = session.forward->update_flops();
  const double reset_per_update = session.reset ? session.reset->update_flops() : 0.0;
  const double failure_per_update = session.failure ? session.failure->update_flops() : 0.0;
  if (session.failure)
    out << ", failure critic K=" << session.failure->ensemble_size() << " (" << failure_per_update / 1e6
              << " MFLOP per update)";
  out << ", " << threads << (threads == 1 ? " thread" : " threads") << ", BLAS " << blas_backend() << "\n";

  const double gemm = gemm_rate(std::min(o.seconds, 3.0));
  out << "GEMM 256x256x256: " << gemm / 1e9 << " GFLOP/s per thread\n";

  // warm-up: until both agents take gradient steps
  TrainerProfile warm;
  trainer.profile(&warm);
  const auto warm_start = Clock::now();
  while (warm.forward_updates == 0 || (session.reset && warm.reset_updates == 0)) {
    trainer.run_episode();
    if (trainer.stalled() || trainer.counters().env_steps > 10000000)
      throw UserError("bench --loop: the agents of '" + o.loop + "' do not start learning (a stalled run?)");
  }
  out << "warm-up: " << trainer.counters().env_steps << " env steps in " << seconds_since(warm_start)
            << " s\n";

  // the measurement: whole episodes for at least --seconds
  TrainerProfile p;
  trainer.profile(&p);
  const int64_t steps_before = trainer.counters().env_steps;
  const auto start = Clock::now();
  do {
    trainer.run_episode();
  } while (seconds_since(start) < o.seconds && !trainer.stalled());
  const double wall = seconds_since(start);
  trainer.profile(nullptr);
  const auto steps = static_cast<double>(trainer.counters().env_steps - steps_before);
  if (steps <= 0) throw UserError("bench --loop: no env step in the measurement (a stalled run?)");

  const double steps_per_second = steps / wall;
  const double flops_per_step = (p.forward_updates * forward_per_update + p.reset_updates * reset_per_update +
                                 p.failure_updates * failure_per_update) / steps;
  const double ceiling = flops_per_step > 0 ? gemm * threads / flops_per_step : 0.0;
  const double bookkeeping = std::max(0.0, wall - p.env - p.act - p.query - p.main_update - p.idle);

  auto ms = [&](double seconds) { return 1e3 * seconds / steps; };
  auto share = [&](double seconds) { return 100.0 * seconds / wall; };
  out << "steps/s: " << steps_per_second << " over " << static_cast<int64_t>(steps) << " env steps (" << wall
            << " s)\n"
            << "FLOPs per env step: " << std::setprecision(3) << flops_per_step / 1e9 << " GFLOP (forward "
            << p.forward_updates / steps << " updates per step, reset " << p.reset_updates / steps;
  if (session.failure) out << ", failure critic " << p.failure_updates / steps;
  out << ")\n"
            << std::setprecision(1) << "ceiling, " << threads << " x the GEMM rate: " << ceiling
            << " steps/s; reached: " << (ceiling > 0 ? 100.0 * steps_per_second / ceiling : 0.0) << "%\n"
            << "where a step's time goes on the calling thread (ms per step, share of the wall time):\n";
  const std::vector<std::pair<std::string, double>> parts{
      {"env", p.env},
      {"act", p.act},
      {"critics' values for the abort rules", p.query},
      {"updates on this thread", p.main_update - p.main_waiting},
      {"helping the other thread's update", p.helping},
      {"idle, waiting for the other thread", p.idle - p.helping + p.main_waiting},
      {"bookkeeping", bookkeeping}};
  for (const auto& [name, seconds] : parts)
    out << "  " << std::left << std::setw(36) << name << std::right << std::setprecision(2) << std::setw(8)
              << ms(seconds) << " ms " << std::setprecision(1) << std::setw(6) << share(seconds) << "%\n";
  out << std::setprecision(2) << "  forward update " << ms(p.forward_update) << " ms, reset update "
            << ms(p.reset_update);
  if (session.failure) out << " ms, failure critic update " << ms(p.failure_update);
  out << " ms per step (on whichever thread)";
  if (two_threads)
    out << std::setprecision(1) << "; the other thread is busy " << share(p.worker_busy) << "% of the time";
  out << "\n";

  if (!o.json_out.empty()) {
    const nlohmann::json report{
        {"config", o.loop},
        {"overrides", o.overrides},
        {"env", config.env.name},
        {"mode", to_string(t.mode)},
        {"threads", threads},
        {"gemm_flops_per_second", gemm},
        {"env_steps", steps},
        {"wall_seconds", wall},
        {"steps_per_second", steps_per_second},
        {"flops_per_step", flops_per_step},
        {"ceiling_steps_per_second", ceiling},
        {"fraction_of_ceiling", ceiling > 0 ? steps_per_second / ceiling : 0.0},
        {"forward_updates_per_step", p.forward_updates / steps},
        {"reset_updates_per_step", p.reset_updates / steps},
        {"failure_updates_per_step", p.failure_updates / steps},
        {"flops_per_update", {{"forward", forward_per_update}, {"reset", reset_per_update},
                              {"failure", failure_per_update}}},
        {"seconds", {{"env", p.env},
                     {"act", p.act},
                     {"query", p.query},
                     {"forward_update", p.forward_update},
                     {"reset_update", p.reset_update},
                     {"failure_update", p.failure_update},
                     {"main_thread_updates", p.main_update - p.main_waiting},
                     {"helping", p.helping},
                     {"idle", p.idle - p.helping + p.main_waiting},
                     {"bookkeeping", bookkeeping},
                     {"other_thread_busy", p.worker_busy}}}};
    write_bench_report(report, o.json_out);
  }
  return 0;
}

}  // namespace lnt::cli
