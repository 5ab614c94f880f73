// summary.json to and from RunSummary.
#include "lnt/experiment/run_summary.hpp"

#include <fstream>
#include <type_traits>

#include <toml++/toml.h>

#include "lnt/config/config.hpp"
#include "lnt/core/error.hpp"

namespace lnt {

namespace {

// The keys of summary.json and the fields they hold, once for both directions
// (the optional grid aside).
template <class Visit, class Summary>
void summary_fields(Visit&& visit, Summary& s) {
  visit("status", s.status);
  visit("message", s.message);
  visit("run", s.run);
  visit("env", s.env);
  visit("mode", s.mode);
  visit("seed", s.seed);
  visit("total_steps", s.total_steps);
  visit("horizon", s.horizon);
  visit("q_min", s.q_min);
  visit("reset_attempts_budget", s.reset_attempts_budget);
  visit("abort_rule", s.abort_rule);
  visit("reset_ensemble_size", s.reset_ensemble_size);
  visit("counters", s.counters);
  visit("lifetime_reward_per_step", s.lifetime_reward_per_step);
  visit("final_eval", s.final_eval);
  visit("resumed", s.resumed);
  visit("wall_seconds", s.wall_seconds);
  visit("env_steps_per_second", s.env_steps_per_second);
}

}  // namespace

void to_json(nlohmann::json& j, const RunSummary& s) {
  j = nlohmann::json::object();
  summary_fields([&j](const char* key, const auto& value) { j[key] = value; }, s);
  if (s.grid) j["grid"] = *s.grid;
  if (s.eval_trend) j["eval_trend"] = *s.eval_trend;
}

void from_json(const nlohmann::json& j, RunSummary& s) {
  summary_fields(
      [&](const char* key, auto& value) {
        if constexpr (std::is_same_v<std::decay_t<decltype(value)>, TrainerCounters>)
          value = counters_from_json(j.at(key));
        else
          j.at(key).get_to(value);
      },
      s);
  s.grid.reset();
  if (j.contains("grid")) s.grid = j.at("grid").get<AbortMapSummary>();
  s.eval_trend.reset();
  if (j.contains("eval_trend")) s.eval_trend = j.at("eval_trend").get<EvalTrend>();
}

namespace {

// run.eval_last_k of a run folder's config.toml; the default where it has none.
int64_t eval_last_k_of(const std::filesystem::path& folder) {
  const int64_t fallback = RunConfig{}.eval_last_k;
  try {
    const toml::table config = toml::parse_file((folder / "config.toml").string());
    return config["run"]["eval_last_k"].value_or(fallback);
  } catch (const toml::parse_error&) {
    return fallback;
  }
}

}  // namespace

RunSummary read_run_summary(const std::filesystem::path& folder) {
  const auto path = folder / "summary.json";
  std::ifstream in(path);
  if (!in) throw UserError("run folder '" + folder.string() + "' has no summary.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  try {
    if (j.is_discarded()) throw std::invalid_argument("not JSON");
    RunSummary s = j.get<RunSummary>();
    if (!s.eval_trend)
      s.eval_trend = eval_trend(run_evaluations(folder / "progress.csv", s.final_eval, s.counters.env_steps),
                                eval_last_k_of(folder));
    return s;
  } catch (const std::exception& e) {
    throw UserError("'" + path.string() + "' is not a summary lnt wrote: " + e.what());
  }
}

}  // namespace lnt
