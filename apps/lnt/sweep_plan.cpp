// The sweep's runs, the plan file, and how each run is made from its folder.
#include "sweep_plan.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lnt/core/plugins.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/sweep/run_metrics.hpp"
#include "lnt/run/run_summary.hpp"

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {


}  // namespace

Sweep describe_sweep(const SweepOptions& options) {
  Sweep sweep;
  const bool file = options.configs.size() == 1 && is_experiment_file(options.configs.front());
  if (file) {
    sweep.spec = load_experiment_spec(options.configs.front());
    sweep.from_file = true;
    const std::string tier = options.tier.empty() ? sweep.spec.default_tier : options.tier;
    const ExperimentTier* found = sweep.spec.find_tier(tier);
    if (!found) {
      std::string list;
      for (const auto& t : sweep.spec.tiers) list += (list.empty() ? "" : ", ") + t.name;
      throw ConfigError(options.configs.front() + ": unknown tier '" + tier + "'; its tiers: " + list);
    }
    sweep.tier = *found;
  } else {
    for (const auto& c : options.configs)
      if (is_experiment_file(c))
        throw UserError("'" + c + "' is an experiment file: give it alone (lnt sweep " + c + " [--tier T])");
    if (!options.tier.empty()) throw UserError("--tier needs an experiment file (experiments/*.toml)");
    sweep.spec.name = "sweep";
    sweep.spec.configs = options.configs;
    sweep.spec.metrics = default_table_metrics();
    sweep.spec.seeds = 3;
  }
  if (options.seeds > 0) {
    sweep.spec.seeds = options.seeds;
    if (sweep.tier) sweep.tier->seeds = options.seeds;
  }
  for (const auto& g : options.grid) {
    GridAxis axis = parse_grid_option(g);
    auto same = std::find_if(sweep.spec.grid.begin(), sweep.spec.grid.end(),
                             [&](const GridAxis& a) { return a.key == axis.key; });
    if (same != sweep.spec.grid.end())
      *same = std::move(axis);
    else
      sweep.spec.grid.push_back(std::move(axis));
  }
  sweep.out = !options.out.empty() ? fs::path(options.out)
              : sweep.from_file     ? fs::path("runs") / sweep.spec.name / sweep.tier->name
                                    : fs::path("runs/sweep");
  return sweep;
}

namespace {

// The first line in which two resolved configs differ, for the message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::stringstream x(a), y(b);
  std::string p, q;
  while (true) {
    const bool more_x = static_cast<bool>(std::getline(x, p)), more_y = static_cast<bool>(std::getline(y, q));
    if (!more_x && !more_y) return "";
    if (!more_x || !more_y || p != q) return "it has '" + (more_x ? p : "") + "', this sweep '" + (more_y ? q : "") + "'";
  }
}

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

void write_plan(const Sweep& sweep, const SweepOptions& options, const std::string& backend) {
  // absolute, so that a Slurm task or a later --collect from elsewhere reads the same files
  nlohmann::json configs = nlohmann::json::array();
  for (const auto& c : options.configs) configs.push_back(fs::absolute(c).lexically_normal().string());
  const nlohmann::json plan{{"backend", backend},
                            {"configs", configs},
                            {"tier", sweep.tier ? sweep.tier->name : ""},
                            {"seeds", options.seeds},
                            {"grid", options.grid},
                            {"overrides", sweep.overrides},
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
                      " runs; this one does not plan its run " + name + "), whose plan, table and figures this one "
                      "would replace: give another --out, or --overwrite to replace it");
}

Sweep read_plan(const fs::path& folder, std::string* backend, nlohmann::json* written) {
  const fs::path path = SweepFolder(folder).plan();
  std::ifstream in(path);
  if (!in)
    throw UserError("'" + folder.string() + "' holds no sweep (no " + path.filename().string() +
                    "): give the --out folder of an `lnt sweep`");
  SweepOptions options;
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
  options.out = folder.string();
  Sweep sweep = describe_sweep(options);
  plan_sweep(sweep, overrides, /*check_configs=*/false);  // checked when it was planned
  if (names_of(sweep.runs) != names)
    throw UserError("the sweep in '" + folder.string() + "' was planned from files that have changed since (" +
                    std::to_string(names.size()) + " runs then, " + std::to_string(sweep.runs.size()) +
                    " now): run the sweep command again, or restore its experiment file and configs");
  if (backend) *backend = plan_backend;
  return sweep;
}

Job plan_job(PlannedRun run, const fs::path& out, bool overwrite) {
  Job job;
  const fs::path folder = out / run.name;
  TrainOptions fresh;
  fresh.config = run.config;
  fresh.overrides = run.overrides;
  TrainOptions again = fresh;
  again.overwrite = true;
  std::error_code ec;
  if (overwrite || !fs::exists(folder, ec)) {
    job.start = Job::Start::fresh;
    job.attempts = {overwrite ? again : fresh};
  } else if (!fs::exists(RunFolder(folder).config(), ec)) {
    job.start = Job::Start::restart;  // stopped before it wrote anything worth keeping
    job.attempts = {again};
  } else {
    // the same run wherever the folder is reached from: output_dir is left out
    const auto resolved = [](ExperimentConfig config) {
      config.run.output_dir = ".";
      return to_toml(config);
    };
    const std::string planned = resolved(load_config(run.config, run.overrides));
    std::string saved;
    try {
      saved = resolved(load_config(RunFolder(folder).config().string()));
    } catch (const ConfigError& e) {
      throw UserError("run folder '" + folder.string() + "' holds a config lnt cannot read (" + e.what() +
                      "); give --overwrite to start its runs again, or another --out");
    }
    if (saved != planned)
      throw UserError("run folder '" + folder.string() + "' holds a run of another config: " +
                      first_difference(saved, planned) + "; give --overwrite to start its runs again, or another --out");
    std::optional<RunSummary> summary;
    if (fs::exists(RunFolder(folder).summary(), ec)) {
      try {
        summary = read_run_summary(folder);
      } catch (const UserError&) {  // unreadable: the run is made again, from its checkpoint if it has one
      }
    }
    if (summary && summary->status != RunStatus::interrupted) {
      job.start = Job::Start::finished;
    } else if (RunFolder(folder).has_checkpoint()) {
      job.start = Job::Start::resume;
      TrainOptions resume;
      resume.resume = folder.string();
      TrainOptions previous = resume;
      previous.resume_previous = true;
      // a damaged latest checkpoint: the one before it; neither readable: the same seed from scratch
      job.attempts = {resume, previous, again};
    } else {
      job.start = Job::Start::restart;
      job.attempts = {again};
    }
  }
  job.run = std::move(run);
  return job;
}

std::vector<std::string> train_argv(const fs::path& self, const TrainOptions& a) {
  std::vector<std::string> argv = {self.string(), "train"};
  if (!a.resume.empty()) {
    argv.insert(argv.end(), {"--resume", a.resume});
    if (a.resume_previous) argv.push_back("--resume-previous");
  } else {
    argv.push_back(a.config);
    argv.insert(argv.end(), a.overrides.begin(), a.overrides.end());
  }
  if (a.overwrite) argv.push_back("--overwrite");
  return argv;
}

namespace {

// The deepest folder that holds every one of `files`.
fs::path common_folder(const std::vector<fs::path>& files) {
  fs::path common = files.front().parent_path();
  for (const fs::path& f : files) {
    const fs::path folder = f.parent_path();
    fs::path shared;
    auto a = common.begin(), b = folder.begin();
    for (; a != common.end() && b != folder.end() && *a == *b; ++a, ++b) shared /= *a;
    common = shared;
  }
  return common;
}

void copy_into(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

}  // namespace

int archive_sweep(const fs::path& folder, const fs::path& dest) {
  nlohmann::json plan;
  const Sweep sweep = read_plan(folder, nullptr, &plan);
  // the inputs: the experiment file and its configs, or the configs given, kept where they lie to each other
  std::vector<fs::path> inputs;
  for (const auto& c : plan.at("configs").get<std::vector<std::string>>())
    inputs.push_back(fs::absolute(fs::path(c).is_relative() ? folder / c : fs::path(c)).lexically_normal());
  const size_t planned = inputs.size();
  if (sweep.from_file)
    for (const auto* list : {&sweep.spec.configs, &sweep.spec.baselines})
      for (const auto& c : *list) inputs.push_back(fs::absolute(c).lexically_normal());
  const fs::path root = common_folder(inputs);
  nlohmann::json configs = nlohmann::json::array();
  for (size_t i = 0; i < inputs.size(); ++i) {
    const fs::path relative = fs::path("inputs") / inputs[i].lexically_relative(root);
    copy_into(inputs[i], dest / relative);
    if (i < planned) configs.push_back(relative.generic_string());
  }
  plan["configs"] = configs;
  fs::create_directories(dest);
  write_file_atomically(SweepFolder(dest).plan(), plan.dump(2) + "\n");

  int copied = 0;
  for (const PlannedRun& run : sweep.runs) {
    const fs::path from = folder / run.name;
    std::error_code ec;
    if (!fs::exists(RunFolder(from).summary(), ec)) continue;
    const RunFolder source(from), copy(dest / run.name);
    for (const auto& [file, into] : {std::pair{source.summary(), copy.summary()}, {source.config(), copy.config()},
                                     {source.progress(), copy.progress()}, {source.phases(), copy.phases()}})
      if (fs::exists(file, ec)) copy_into(file, into);
    ++copied;
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const fs::path& p = entry.path();
    const std::string ext = p.extension().string();
    const SweepFolder sweep_folder(folder);
    if (entry.is_regular_file() && p != sweep_folder.plan() && p != sweep_folder.lock() &&
        (ext == ".txt" || ext == ".csv" || ext == ".json" || ext == ".md"))
      copy_into(p, dest / p.filename());
  }
  if (fs::is_directory(SweepFolder(folder).plots(), ec))
    for (const auto& entry : fs::directory_iterator(SweepFolder(folder).plots(), ec))
      if (entry.is_regular_file() && entry.path().extension() == ".png")
        copy_into(entry.path(), SweepFolder(dest).plots() / entry.path().filename());
  return copied;
}

}  // namespace lnt::cli
