// summary.json to and from RunSummary.
#include "lnt/experiment/run_summary.hpp"

#include <fstream>

#include "lnt/core/error.hpp"

namespace lnt {

void to_json(nlohmann::json& j, const RunSummary& s) {
  j = {{"status", s.status},
       {"message", s.message},
       {"run", s.run},
       {"env", s.env},
       {"mode", s.mode},
       {"seed", s.seed},
       {"total_steps", s.total_steps},
       {"horizon", s.horizon},
       {"q_min", s.q_min},
       {"reset_attempts_budget", s.reset_attempts_budget},
       {"abort_rule", s.abort_rule},
       {"reset_ensemble_size", s.reset_ensemble_size},
       {"counters", s.counters},
       {"lifetime_reward_per_step", s.lifetime_reward_per_step},
       {"final_eval", s.final_eval},
       {"resumed", s.resumed},
       {"wall_seconds", s.wall_seconds},
       {"env_steps_per_second", s.env_steps_per_second}};
  if (s.grid) j["grid"] = *s.grid;
}

void from_json(const nlohmann::json& j, RunSummary& s) {
  j.at("status").get_to(s.status);
  j.at("message").get_to(s.message);
  j.at("run").get_to(s.run);
  j.at("env").get_to(s.env);
  j.at("mode").get_to(s.mode);
  j.at("seed").get_to(s.seed);
  j.at("total_steps").get_to(s.total_steps);
  j.at("horizon").get_to(s.horizon);
  j.at("q_min").get_to(s.q_min);
  j.at("reset_attempts_budget").get_to(s.reset_attempts_budget);
  j.at("abort_rule").get_to(s.abort_rule);
  j.at("reset_ensemble_size").get_to(s.reset_ensemble_size);
  nlohmann::json counters = j.at("counters");
  if (!counters.contains("hand_backs")) counters["hand_backs"] = 0;  // written before hand-backs
  counters.get_to(s.counters);
  j.at("lifetime_reward_per_step").get_to(s.lifetime_reward_per_step);
  j.at("final_eval").get_to(s.final_eval);
  j.at("resumed").get_to(s.resumed);
  j.at("wall_seconds").get_to(s.wall_seconds);
  j.at("env_steps_per_second").get_to(s.env_steps_per_second);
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
