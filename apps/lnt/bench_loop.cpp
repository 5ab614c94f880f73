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
#include "lnt/agents/failure_critic.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/agent_facets.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/run/session.hpp"

namespace lnt::cli {

namespace {

// "sac K=5 (1.2 MFLOP per update)": a learner, its ensemble and its cost.
std::string describe_learner(const std::string& name, int64_t ensemble_size, double update_flops) {
  std::ostringstream s;
  s << name << " K=" << ensemble_size << " (" << std::fixed << std::setprecision(1) << update_flops / 1e6
    << " MFLOP per update)";
  return s.str();
}

std::string describe_agent(const std::string& algo, const Agent& agent) {
  const CriticValues* critics = facet<CriticValues>(agent);
  return describe_learner(algo, critics ? critics->ensemble_size() : 0, update_flops_of(agent));
}

// A config's loop as measured: its learners' FLOPs per update and what the measurement saw.
struct LoopRun {
  std::string env;
  Mode mode = Mode::lnt;
  int threads = 1;
  bool failure = false;                                                // With the failure critic.
  double forward_flops = 0.0, reset_flops = 0.0, failure_flops = 0.0;  // Per update; 0 for a learner it lacks.
  double gemm = 0.0;                                                   // FLOP/s per thread.
  TrainerProfile p;
  double steps = 0.0, wall = 0.0;

  double steps_per_second() const { return steps / wall; }
  double flops_per_step() const {
    return (p.forward_updates * forward_flops + p.reset_updates * reset_flops + p.failure_updates * failure_flops) /
           steps;
  }
  double ceiling() const { return flops_per_step() > 0 ? gemm * threads / flops_per_step() : 0.0; }
  double fraction_of_ceiling() const { return ceiling() > 0 ? steps_per_second() / ceiling() : 0.0; }
  double bookkeeping() const { return std::max(0.0, wall - p.env - p.act - p.query - p.main_update - p.idle); }
  double main_thread_updates() const { return p.main_update - p.main_waiting; }
  double idle() const { return p.idle - p.helping + p.main_waiting; }
};

// The config's learners, threads and BLAS, and the GEMM rate.
void describe_loop(std::ostream& out, const BenchOptions& o, const ExperimentConfig& config, const Session& session,
                   LoopRun& run) {
  out << std::fixed << std::setprecision(1) << "lnt bench --loop " << o.loop << ": " << config.env.name << ", mode "
      << to_string(run.mode) << ", forward " << describe_agent(config.forward.algo, *session.forward);
  if (session.reset) out << ", reset " << describe_agent(config.reset.algo, *session.reset);
  if (session.failure)
    out << ", " << describe_learner("failure critic", session.failure->ensemble_size(), run.failure_flops);
  out << ", " << run.threads << (run.threads == 1 ? " thread" : " threads") << ", BLAS " << describe_blas() << "\n";
  run.gemm = gemm_rate(std::min(o.seconds, 3.0));
  out << "GEMM 256x256x256: " << run.gemm / 1e9 << " GFLOP/s per thread\n";
}

// Episodes until both agents take gradient steps.
void warm_up(std::ostream& out, const std::string& loop, Session& session) {
  Trainer& trainer = *session.trainer;
  TrainerProfile warm;
  trainer.profile(&warm);
  const auto warm_start = Clock::now();
  while (warm.forward_updates == 0 || (session.reset && warm.reset_updates == 0)) {
    trainer.run_episode();
    if (trainer.stalled() || trainer.counters().env_steps > 10000000)
      throw UserError("bench --loop: the agents of '" + loop + "' do not start learning (a stalled run?)");
  }
  trainer.profile(nullptr);
  out << "warm-up: " << trainer.counters().env_steps << " env steps in " << seconds_since(warm_start) << " s\n";
}

// Whole episodes for at least `seconds`, profiled.
void measure(Trainer& trainer, double seconds, LoopRun& run) {
  trainer.profile(&run.p);
  const int64_t steps_before = trainer.counters().env_steps;
  const auto start = Clock::now();
  do {
    trainer.run_episode();
  } while (seconds_since(start) < seconds && !trainer.stalled());
  run.wall = seconds_since(start);
  trainer.profile(nullptr);
  run.steps = static_cast<double>(trainer.counters().env_steps - steps_before);
  if (run.steps <= 0) throw UserError("bench --loop: no env step in the measurement (a stalled run?)");
}

void print_loop_figures(std::ostream& out, const LoopRun& run) {
  const TrainerProfile& p = run.p;
  auto ms = [&](double seconds) { return 1e3 * seconds / run.steps; };
  auto share = [&](double seconds) { return 100.0 * seconds / run.wall; };
  out << "steps/s: " << run.steps_per_second() << " over " << static_cast<int64_t>(run.steps) << " env steps ("
      << run.wall << " s)\n"
      << "FLOPs per env step: " << std::setprecision(3) << run.flops_per_step() / 1e9 << " GFLOP (forward "
      << p.forward_updates / run.steps << " updates per step, reset " << p.reset_updates / run.steps;
  if (run.failure) out << ", failure critic " << p.failure_updates / run.steps;
  out << ")\n"
      << std::setprecision(1) << "ceiling, " << run.threads << " x the GEMM rate: " << run.ceiling()
      << " steps/s; reached: " << 100.0 * run.fraction_of_ceiling() << "%\n"
      << "where a step's time goes on the calling thread (ms per step, share of the wall time):\n";
  const std::vector<std::pair<std::string, double>> parts{{"env", p.env},
                                                          {"act", p.act},
                                                          {"critics' values for the abort rules", p.query},
                                                          {"updates on this thread", run.main_thread_updates()},
                                                          {"helping the other thread's update", p.helping},
                                                          {"idle, waiting for the other thread", run.idle()},
                                                          {"bookkeeping", run.bookkeeping()}};
  for (const auto& [name, seconds] : parts)
    out << "  " << std::left << std::setw(36) << name << std::right << std::setprecision(2) << std::setw(8)
        << ms(seconds) << " ms " << std::setprecision(1) << std::setw(6) << share(seconds) << "%\n";
  out << std::setprecision(2) << "  forward update " << ms(p.forward_update) << " ms, reset update "
      << ms(p.reset_update);
  if (run.failure) out << " ms, failure critic update " << ms(p.failure_update);
  out << " ms per step (on whichever thread)";
  if (run.threads == 2)
    out << std::setprecision(1) << "; the other thread is busy " << share(p.worker_busy) << "% of the time";
  out << "\n";
}

nlohmann::json loop_report(const BenchOptions& o, const LoopRun& run) {
  const TrainerProfile& p = run.p;
  return {{"config", o.loop},
          {"overrides", o.overrides},
          {"env", run.env},
          {"mode", to_string(run.mode)},
          {"threads", run.threads},
          {"blas", describe_blas()},
          {"gemm_flops_per_second", run.gemm},
          {"env_steps", run.steps},
          {"wall_seconds", run.wall},
          {"steps_per_second", run.steps_per_second()},
          {"flops_per_step", run.flops_per_step()},
          {"ceiling_steps_per_second", run.ceiling()},
          {"fraction_of_ceiling", run.fraction_of_ceiling()},
          {"forward_updates_per_step", p.forward_updates / run.steps},
          {"reset_updates_per_step", p.reset_updates / run.steps},
          {"failure_updates_per_step", p.failure_updates / run.steps},
          {"flops_per_update",
           {{"forward", run.forward_flops}, {"reset", run.reset_flops}, {"failure", run.failure_flops}}},
          {"seconds",
           {{"env", p.env},
            {"act", p.act},
            {"query", p.query},
            {"forward_update", p.forward_update},
            {"reset_update", p.reset_update},
            {"failure_update", p.failure_update},
            {"main_thread_updates", run.main_thread_updates()},
            {"helping", p.helping},
            {"idle", run.idle()},
            {"bookkeeping", run.bookkeeping()},
            {"other_thread_busy", p.worker_busy}}}};
}

}  // namespace

int run_loop_bench(const BenchOptions& o) {
  std::ostream& out = bench_text_stream(o);
  if (const std::string warning = configure_runtime(); !warning.empty()) std::cerr << warning << "\n";
  ExperimentConfig config = load_config(o.loop, o.overrides);
  if (config.lnt.real_time_hz > 0.0)  // its steps wait for the clock, not for the updates it times
    throw ConfigError(
        "bench --loop times the synchronous loop; the real-time loop (lnt.real_time_hz) runs at its control "
        "rate: lnt train writes its latencies and updates per env step into summary.json's real_time");
  Session session(config);
  LoopRun run;
  run.env = config.env.name;
  run.mode = session.trainer_config.mode;
  run.threads = session.trainer_config.parallel_updates ? 2 : 1;
  run.failure = session.failure != nullptr;
  run.forward_flops = update_flops_of(*session.forward);
  run.reset_flops = session.reset ? update_flops_of(*session.reset) : 0.0;
  run.failure_flops = session.failure ? session.failure->update_flops() : 0.0;
  describe_loop(out, o, config, session, run);
  warm_up(out, o.loop, session);
  measure(*session.trainer, o.seconds, run);
  print_loop_figures(out, run);
  if (!o.json_out.empty()) write_bench_report(loop_report(o, run), o.json_out);
  return 0;
}

}  // namespace lnt::cli
