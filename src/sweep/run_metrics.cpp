// The per-run figures of comparisons, read off a run's summary.
#include "lnt/sweep/run_metrics.hpp"

namespace lnt {

namespace {

using S = const RunSummary&;
using Value = std::optional<double>;

double count(int64_t n) { return static_cast<double>(n); }

using B = Better;

// What the protocol counts: hard resets and early aborts.
std::vector<RunMetric> protocol_metrics() {
  return {
      {"hard_resets", "hard resets", "hard resets over the run", 1, 18, B::lower,
       [](S s) -> Value { return count(s.counters.hard_resets); }},
      {"hard_resets_per_episode", "per episode",
       "hard resets per forward episode, episodes without an env step not counted (status quo: 1)", 2, 14, B::lower,
       [](S s) -> Value { return s.hard_resets_per_episode(); }},
      {"early_aborts", "early aborts", "forward episodes ended by a veto (of the reset critics or the failure critic)",
       1, 18, B::neither, [](S s) -> Value { return count(s.counters.early_aborts); }},
      {"irreversible_visits", "irreversible", "entries into an irreversible state (falls, holes, pits)", 1, 16,
       B::lower, [](S s) -> Value { return count(s.counters.irreversible_visits); }},
  };
}

// The deployed forward policy and the reward over the run.
std::vector<RunMetric> evaluation_metrics() {
  return {
      {"eval_success", "eval success", "deployed forward policy: success rate at the end", 2, 14, B::higher,
       [](S s) -> Value { return s.final_eval.success_rate; }},
      {"eval_return", "eval return", "deployed forward policy: return per episode at the end", 1, 16, B::higher,
       [](S s) -> Value { return s.final_eval.mean_return; }},
      {"eval_success_last_k", "last-K success",
       "deployed success rate, mean of the last K evaluations (run.eval_last_k)", 2, 16, B::higher,
       [](S s) -> Value { return s.eval_trend ? Value(s.eval_trend->last_k_success) : std::nullopt; }},
      {"eval_return_last_k", "last-K return",
       "deployed return per episode, mean of the last K evaluations (run.eval_last_k)", 1, 15, B::higher,
       [](S s) -> Value { return s.eval_trend ? Value(s.eval_trend->last_k_return) : std::nullopt; }},
      {"eval_success_auc", "success AUC", "deployed success rate over the run: area under its curve / its span", 2, 13,
       B::higher, [](S s) -> Value { return s.eval_trend ? Value(s.eval_trend->success_auc) : std::nullopt; }},
      {"eval_return_auc", "return AUC", "deployed return over the run: area under its curve / its span", 1, 12,
       B::higher, [](S s) -> Value { return s.eval_trend ? Value(s.eval_trend->return_auc) : std::nullopt; }},
      {"reward_per_step", "reward/step", "forward reward per env step over the whole run (lifetime)", 3, 16, B::higher,
       [](S s) -> Value { return s.lifetime_reward_per_step; }},
  };
}

// Why: where aborts fall on grids, falls, resets, the failure critic, idle, who took the steps.
std::vector<RunMetric> diagnostic_metrics() {
  return {
      {"fraction_aborts_next_to_absorbing", "aborts near abs.",
       "grids: the share of early aborts made next to an absorbing cell (in time)", 2, 16, B::higher,
       [](S s) -> Value {
         if (!s.grid || s.counters.early_aborts == 0) return std::nullopt;
         return s.grid->fraction_aborts_next_to_absorbing;
       }},
      {"late_aborts", "late aborts", "grids: early aborts made too late, in an absorbing cell", 1, 14, B::lower,
       [](S s) -> Value {
         if (!s.grid) return std::nullopt;
         return count(s.grid->aborts_in_absorbing);
       }},
      {"eval_falls", "eval falls", "deployed forward policy: fraction of episodes ending irreversibly", 2, 14, B::lower,
       [](S s) -> Value { return s.final_eval.irreversible_rate; }},
      {"reset_success_rate", "reset success", "reset phases that took a step and brought the system back", 2, 15,
       B::higher,
       [](S s) -> Value {
         const auto& c = s.counters;
         if (c.stepped_reset_phases < 0)  // an older summary: every reset phase, empty ones too
           return c.reset_attempts == 0 ? Value() : Value(count(c.reset_successes) / count(c.reset_attempts));
         if (c.stepped_reset_phases == 0) return std::nullopt;
         return count(c.stepped_reset_successes) / count(c.stepped_reset_phases);
       }},
      {"aborts_by_failure_critic", "by failure critic", "with [failure]: early aborts the failure critic voted for", 1,
       18, B::neither, [](S s) -> Value { return count(s.counters.aborts_by_failure_critic); }},
      {"post_abort_fall_rate", "post-abort falls", "the share of reset phases after an early abort that end in a fall",
       2, 17, B::lower,
       [](S s) -> Value {
         if (s.counters.early_aborts == 0) return std::nullopt;
         return count(s.counters.post_abort_falls) / count(s.counters.early_aborts);
       }},
      {"reset_phase_falls", "reset-phase falls", "entries into an irreversible state during reset phases", 1, 18,
       B::lower, [](S s) -> Value { return count(s.counters.reset_phase_falls); }},
      {"idle_return", "idle return",
       "the zero action (doing nothing): return per episode on the final evaluation's episodes", 1, 14, B::neither,
       [](S s) -> Value { return s.idle_eval ? Value(s.idle_eval->mean_return) : std::nullopt; }},
      {"forward_steps", "fwd steps", "env steps the forward agent took (practice at the task)", 0, 12, B::neither,
       [](S s) -> Value { return count(s.counters.forward_steps); }},
      {"reset_steps", "reset steps", "env steps the reset agent took", 0, 13, B::neither,
       [](S s) -> Value { return count(s.counters.reset_steps); }},
      {"first_step_vetoes", "vetoed at 1st", "forward episodes vetoed before their first step", 0, 14, B::neither,
       [](S s) -> Value { return count(s.counters.first_step_vetoes); }},
      {"full_episodes", "reached T", "forward episodes that ran all T steps", 0, 11, B::neither,
       [](S s) -> Value { return count(s.counters.full_episodes); }},
      {"stall_hard_resets", "stall resets", "hard resets after lnt.stall_limit vetoed episodes in a row", 1, 14,
       B::lower, [](S s) -> Value { return count(s.counters.stall_hard_resets); }},
      {"empty_episodes", "empty episodes", "episodes without an env step (a veto inside the reset set)", 0, 16,
       B::neither,
       [](S s) -> Value { return s.counters.empty_episodes < 0 ? Value() : Value(count(s.counters.empty_episodes)); }},
  };
}

// What the phase records say (phases.csv; absent before them): resets by where they began, the critics' bias.
Value share(int64_t part, int64_t whole) { return whole > 0 ? Value(count(part) / count(whole)) : std::nullopt; }

std::vector<RunMetric> phase_metrics() {
  return {
      {"reversible_reset_success", "reset ok (rev.)",
       "second half of training: reset phases that took a step from a reversible state and reached the reset set", 2,
       17, B::higher,
       [](S s) -> Value {
         return s.phases ? share(s.phases->second_half_reversible_reached, s.phases->second_half_reversible)
                         : std::nullopt;
       }},
      {"reset_began_fallen", "began fallen",
       "second half of training: the share of reset phases (with a step) that began in an irreversible state", 2, 14,
       B::lower,
       [](S s) -> Value {
         return s.phases ? share(s.phases->second_half_began_fallen, s.phases->second_half_reset_phases) : std::nullopt;
       }},
      {"calibration_bias", "Q bias", "reset critics: mean Q at a reset phase's start minus the return it earned", 1, 10,
       B::neither, [](S s) -> Value { return s.phases ? s.phases->calibration_bias : std::nullopt; }},
      {"falls_per_forward_step", "falls/fwd step", "forward phases that fell, per forward step", 5, 16, B::lower,
       [](S s) -> Value { return s.phases ? s.phases->falls_per_forward_step : std::nullopt; }},
  };
}

}  // namespace

const std::vector<RunMetric>& run_metrics() {
  static const std::vector<RunMetric> list = [] {
    std::vector<RunMetric> all;
    for (auto group : {protocol_metrics, evaluation_metrics, diagnostic_metrics, phase_metrics}) {
      const std::vector<RunMetric> metrics = group();
      all.insert(all.end(), metrics.begin(), metrics.end());
    }
    return all;
  }();
  return list;
}

const char* to_string(Better better) {
  switch (better) {
    case Better::higher:
      return "higher";
    case Better::lower:
      return "lower";
    case Better::neither:
      break;
  }
  return "neither";
}

const RunMetric* find_run_metric(const std::string& name) {
  for (const RunMetric& m : run_metrics())
    if (name == m.name) return &m;
  return nullptr;
}

const RunMetric& run_metric(const std::string& name) {
  if (const RunMetric* m = find_run_metric(name)) return *m;
  throw std::invalid_argument("no metric is called '" + name + "'");
}

const std::vector<std::string>& default_table_metrics() {
  static const std::vector<std::string> names{"hard_resets",         "hard_resets_per_episode",
                                              "early_aborts",        "irreversible_visits",
                                              "eval_success",        "eval_return",
                                              "reward_per_step",     "fraction_aborts_next_to_absorbing",
                                              "eval_success_last_k", "eval_return_last_k",
                                              "forward_steps",       "reset_steps",
                                              "first_step_vetoes",   "full_episodes"};
  return names;
}

}  // namespace lnt
