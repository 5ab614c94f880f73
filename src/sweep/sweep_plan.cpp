// The sweep's plan: the experiment a request names, its runs, the plan file and the out folder's checks.
#include "lnt/sweep/sweep_plan.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/core/plugins.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/sweep/run_metrics.hpp"

namespace lnt {
namespace fs = std::filesystem;

Sweep describe_sweep(const SweepRequest& request) {
  Sweep sweep;
  const bool file = request.configs.size() == 1 && is_experiment_file(request.configs.front());
  if (file) {
    sweep.spec = load_experiment_spec(request.configs.front());
    sweep.from_file = true;
    const std::string tier = request.tier.empty() ? sweep.spec.default_tier : request.tier;
    const ExperimentTier* found = sweep.spec.find_tier(tier);
    if (!found) {
      std::string list;
      for (const auto& t : sweep.spec.tiers) list += (list.empty() ? "" : ", ") + t.name;
      throw ConfigError(request.configs.front() + ": unknown tier '" + tier + "'; its tiers: " + list);
    }
    sweep.tier = *found;
  } else {
    for (const auto& c : request.configs)
      if (is_experiment_file(c))
        throw UserError("'" + c + "' is an experiment file: give it alone (lnt sweep " + c + " [--tier T])");
    if (!request.tier.empty()) throw UserError("--tier needs an experiment file (experiments/*.toml)");
    sweep.spec.name = "sweep";
    sweep.spec.configs = request.configs;
    sweep.spec.metrics = default_table_metrics();
    sweep.spec.seeds = 3;
  }
  if (request.seeds > 0) {
    sweep.spec.seeds = request.seeds;
    if (sweep.tier) sweep.tier->seeds = request.seeds;
  }
  for (const auto& g : request.grid) {
    GridAxis axis = parse_grid_option(g);
    auto same = std::find_if(sweep.spec.grid.begin(), sweep.spec.grid.end(),
                             [&](const GridAxis& a) { return a.key == axis.key; });
    if (same != sweep.spec.grid.end())
      *same = std::move(axis);
    else
      sweep.spec.grid.push_back(std::move(axis));
  }
  sweep.out = !request.out.empty() ? fs::path(request.out)
              : sweep.from_file    ? fs::path("runs") / sweep.spec.name / sweep.tier->name
                                   : fs::path("runs/sweep");
  return sweep;
}

namespace {

std::vector<std::string> names_of(const std::vector<PlannedRun>& runs) {
  std::vector<std::string> names;
  for (const auto& r : runs) names.push_back(r.name);
  return names;
}

}  // namespace

void plan_sweep(Sweep& sweep, const std::vector<std::string>& overrides, bool check_configs) {
  sweep.overrides = overrides;
  sweep.runs = plan_runs(sweep.spec, sweep.tier ? &*sweep.tier : nullptr, overrides, sweep.out, check_configs);
  std::stable_sort(sweep.runs.begin(), sweep.runs.end(),
                   [](const PlannedRun& a, const PlannedRun& b) { return a.seed < b.seed; });
}

std::vector<std::string> thread_policy(const std::vector<std::string>& user_overrides, double cores_per_run) {
  std::vector<std::string> common = user_overrides;
  const bool user_chose = std::any_of(common.begin(), common.end(),
                                      [](const std::string& o) { return o.rfind("lnt.parallel_updates=", 0) == 0; });
  if (!user_chose && cores_per_run < 2) common.push_back("lnt.parallel_updates=false");
  return common;
}

void write_plan(const Sweep& sweep, const SweepRequest& request, const std::string& backend) {
  // absolute, so that a Slurm task or a later --collect from elsewhere reads the same files
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& c : request.configs) configs.push_back(fs::absolute(c).lexically_normal().string());
  const nlohmann::json plan{
      {"backend", backend},          {"configs", configs},   {"tier", sweep.tier ? sweep.tier->name : ""},
      {"seeds", request.seeds},      {"grid", request.grid}, {"overrides", sweep.overrides},
      {"runs", names_of(sweep.runs)}};
  write_file_atomically(SweepFolder(sweep.out).plan(), plan.dump(2) + "\n");
  record_plugins(sweep.out);  // --status, --collect and Slurm tasks load them again
}

int64_t steps_done(const fs::path& folder) {
  std::ifstream in(RunFolder(folder).progress(), std::ios::binary);
  if (!in) return -1;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 4096);  // the last rows are enough
  in.seekg(from);
  std::string text(static_cast<size_t>(size - from), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  std::istringstream lines(text);
  std::string line, last;
  std::getline(lines, line);  // the header, or a row the seek cut short
  while (std::getline(lines, line))
    if (!line.empty()) last = line;
  if (last.empty()) return -1;
  const auto a = last.find(',');
  return a == std::string::npos ? -1 : std::atoll(last.c_str() + a + 1);  // env_steps is the second column
}

void check_plan_folder(const Sweep& sweep, bool overwrite) {
  const fs::path path = SweepFolder(sweep.out).plan();
  std::error_code ec;
  if (overwrite || !fs::exists(path, ec)) return;
  std::vector<std::string> held;
  try {
    std::ifstream in(path);
    held = nlohmann::json::parse(in).at("runs").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception&) {
    throw UserError("'" + path.string() + "' is damaged: give another --out, or --overwrite to plan this sweep there");
  }
  const std::vector<std::string> planned = names_of(sweep.runs);
  for (const std::string& name : held)
    if (std::find(planned.begin(), planned.end(), name) == planned.end())
      throw UserError("'" + sweep.out.string() + "' holds another sweep (" + std::to_string(held.size()) +
                      " runs; this one does not plan its run " + name +
                      "), whose plan, table and figures this one "
                      "would replace: give another --out, or --overwrite to replace it");
}

Sweep read_plan(const fs::path& folder, std::string* backend, nlohmann::json* written) {
  const fs::path path = SweepFolder(folder).plan();
  std::ifstream in(path);
  if (!in)
    throw UserError("'" + folder.string() + "' holds no sweep (no " + path.filename().string() +
                    "): give the --out folder of an `lnt sweep`");
  SweepRequest options;
  std::vector<std::string> overrides, names;
  std::string plan_backend;
  try {
    nlohmann::json plan = nlohmann::json::parse(in);
    options.configs = plan.at("configs").get<std::vector<std::string>>();
    for (auto& c : options.configs)  // an archived sweep names its inputs relative to its folder
      if (fs::path(c).is_relative()) c = (folder / c).lexically_normal().string();
    options.tier = plan.at("tier").get<std::string>();
    options.seeds = plan.at("seeds").get<int>();
    options.grid = plan.at("grid").get<std::vector<std::string>>();
    overrides = plan.at("overrides").get<std::vector<std::string>>();
    names = plan.at("runs").get<std::vector<std::string>>();
    plan_backend = plan.value("backend", "local");
    if (written) *written = std::move(plan);
  } catch (const nlohmann::json::exception& e) {
    throw UserError("'" + path.string() + "' is damaged (" + e.what() + ")");
  }
  options.out = folder;
  Sweep sweep = describe_sweep(options);
  plan_sweep(sweep, overrides, /*check_configs=*/false);  // checked when it was planned
  if (names_of(sweep.runs) != names)
    throw UserError("the sweep in '" + folder.string() + "' was planned from files that have changed since (" +
                    std::to_string(names.size()) + " runs then, " + std::to_string(sweep.runs.size()) +
                    " now): run the sweep command again, or restore its experiment file and configs");
  if (backend) *backend = plan_backend;
  return sweep;
}

int64_t total_steps_of(const PlannedRun& run) { return load_run_settings(run.config, run.overrides).total_steps; }

}  // namespace lnt
