// summary.json to and from RunSummary.
#include "lnt/run/run_summary.hpp"

#include <fstream>
#include <type_traits>

#include <toml++/toml.h>

#include "lnt/config/config.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/registry.hpp"
#include "lnt/run/baseline.hpp"
#include "lnt/run/folders.hpp"

namespace lnt {

namespace {

const Choices<RunStatus>& choices_of(RunStatus) { return kRunStatuses; }
const Choices<Mode>& choices_of(Mode) { return kModes; }
const Choices<AbortRule>& choices_of(AbortRule) { return kAbortRules; }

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
  summary_fields(
      [&j](const char* key, const auto& value) {
        if constexpr (std::is_enum_v<std::decay_t<decltype(value)>>)
          j[key] = name_of(choices_of(value), value);
        else
          j[key] = value;
      },
      s);
  if (s.grid) j["grid"] = *s.grid;
  if (s.eval_trend) j["eval_trend"] = *s.eval_trend;
  if (s.idle_eval) j["idle_eval"] = *s.idle_eval;
  if (s.protocol) j["protocol"] = to_string(*s.protocol);
  if (s.phases) j["phases"] = *s.phases;
  if (s.build) j["build"] = *s.build;
  if (s.real_time) j["real_time"] = *s.real_time;
}

void from_json(const nlohmann::json& j, RunSummary& s) {
  summary_fields(
      [&](const char* key, auto& value) {
        using Value = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, TrainerCounters>) {
          value = counters_from_json(j.at(key));
        } else if constexpr (std::is_enum_v<Value>) {
          const std::string name = j.at(key).get<std::string>();
          const std::optional<Value> named = value_of(choices_of(value), name);
          if (!named) throw std::invalid_argument(std::string(key) + " \"" + name + "\" is not one lnt writes");
          value = *named;
        } else {
          j.at(key).get_to(value);
        }
      },
      s);
  s.grid.reset();
  if (j.contains("grid")) s.grid = j.at("grid").get<AbortMapSummary>();
  s.eval_trend.reset();
  if (j.contains("eval_trend")) s.eval_trend = j.at("eval_trend").get<EvalTrend>();
  s.idle_eval.reset();
  if (j.contains("idle_eval")) s.idle_eval = j.at("idle_eval").get<EvalResult>();
  s.protocol.reset();
  if (j.contains("protocol")) {
    const std::string name = j.at("protocol").get<std::string>();
    s.protocol = value_of(kProtocols, name);
    if (!s.protocol) throw std::invalid_argument("protocol \"" + name + "\" is not one lnt writes");
  }
  s.phases.reset();
  if (j.contains("phases")) s.phases = j.at("phases").get<PhaseSummary>();
  s.build.reset();
  if (j.contains("build")) s.build = j.at("build");
  s.real_time.reset();
  if (j.contains("real_time")) s.real_time = j.at("real_time");
}

namespace {

// run.eval_last_k of a run folder's config.toml; the default where it has none.
int64_t eval_last_k_of(const std::filesystem::path& folder) {
  const int64_t fallback = RunConfig{}.eval_last_k;
  try {
    const toml::table config = toml::parse_file(RunFolder(folder).config().string());
    return config["run"]["eval_last_k"].value_or(fallback);
  } catch (const toml::parse_error&) {
    return fallback;
  }
}

// The zero action's deployed evaluation on the task of the folder's
// config.toml, on the final evaluation's episodes: what a summary written
// before idle_eval existed lacks. nullopt when the config cannot say the task.
std::optional<EvalResult> idle_eval_of(const std::filesystem::path& folder, const RunSummary& s) {
  try {
    const toml::table config = toml::parse_file(RunFolder(folder).config().string());
    EnvConfig env;
    env.name = s.env;
    env.horizon = s.horizon;
    env.reset_reward = config["env"]["reset_reward"].value_or(std::string());
    env.terminate_on_fall = config["env"]["terminate_on_fall"].value_or(false);
    if (const toml::array* map = config["env"]["map"].as_array())
      for (const auto& row : *map) env.map.push_back(row.value_or(std::string()));
    const std::unique_ptr<Environment> task = make_environment(env);
    return idle_evaluation(*task, s.horizon, std::max<int64_t>(s.final_eval.episodes, 1), evaluation_seed(s.seed));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

RunSummary read_run_summary(const std::filesystem::path& folder) {
  const auto path = RunFolder(folder).summary();
  std::ifstream in(path);
  if (!in) throw UserError("run folder '" + folder.string() + "' has no summary.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  try {
    if (j.is_discarded()) throw std::invalid_argument("not JSON");
    RunSummary s = j.get<RunSummary>();
    if (!s.eval_trend)
      s.eval_trend = eval_trend(run_evaluations(RunFolder(folder).progress(), s.final_eval, s.counters.env_steps),
                                eval_last_k_of(folder));
    if (!s.idle_eval) s.idle_eval = idle_eval_of(folder, s);
    return s;
  } catch (const std::exception& e) {
    throw UserError("'" + path.string() + "' is not a summary lnt wrote: " + e.what());
  }
}

}  // namespace lnt
