// summary.json to and from RunSummary.
#include "lnt/experiment/run_summary.hpp"

#include <fstream>
#include <type_traits>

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
}

RunSummary read_run_summary(const std::filesystem::path& folder) {
  const auto path = folder / "summary.json";
  std::ifstream in(path);
  if (!in) throw UserError("run folder '" + folder.string() + "' has no summary.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  try {
    if (j.is_discarded()) throw std::invalid_argument("not JSON");
    return j.get<RunSummary>();
  } catch (const std::exception& e) {
    throw UserError("'" + path.string() + "' is not a summary lnt wrote: " + e.what());
  }
}

}  // namespace lnt
