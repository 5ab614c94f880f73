// `lnt sweep` and `lnt demo`: run configs, or an experiment file's grid at one
// budget tier, over seeds as child processes, a few at a time; skip the runs
// already finished and resume the interrupted ones from their checkpoints;
// then print a comparison table and write it with figures.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/experiment/experiment.hpp"
#include "lnt/experiment/experiment_plan.hpp"
#include "lnt/experiment/folder_lock.hpp"
#include "lnt/experiment/run_folder.hpp"
#include "lnt/experiment/run_metrics.hpp"
#include "lnt/experiment/run_summary.hpp"
#include "lnt/experiment/runtime.hpp"

extern char** environ;

namespace lnt::cli {
namespace fs = std::filesystem;

std::string bundled_config_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path beside = exe.parent_path().parent_path() / "share" / "lnt" / "configs";
  if (!ec && fs::exists(beside, ec)) return beside.string();
  return "configs";
}

namespace {

// One planned run and how this sitting makes it.
struct Job {
  PlannedRun run;
  enum class Start { fresh, resume, restart, finished } start = Start::fresh;
  std::vector<std::string> argv;                   // `lnt train ...`; empty when finished.
  std::vector<std::vector<std::string>> fallbacks;  // Tried in turn should resuming fail.
};

// Mean and sample standard deviation.
struct Stat {
  double mean = 0, sd = 0;
};

Stat stat(const std::vector<double>& v) {
  Stat s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  if (v.size() > 1) {
    for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(s.sd / (v.size() - 1));
  }
  return s;
}

std::string format(const Stat& s, int precision) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << s.mean << " +- " << s.sd;
  return o.str();
}

std::vector<double> values_of(const std::vector<RunSummary>& summaries, const RunMetric& metric) {
  std::vector<double> out;
  for (const auto& s : summaries)
    if (const auto v = metric.value(s)) out.push_back(*v);
  return out;
}

// What the sweep runs: an experiment file at a tier, or configs from the command line.
struct Sweep {
  ExperimentSpec spec;
  std::optional<ExperimentTier> tier;  // With the command line's seeds, if given.
  bool from_file = false;
  fs::path out;
};

Sweep describe(const SweepOptions& options) {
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

// Two threads per run pay only while a core is free for each: with more runs
// at once, every hand-off between them waits for the scheduler. Returns the
// overrides every run gets on top of the plan's.
std::vector<std::string> thread_policy(const SweepOptions& options) {
  std::vector<std::string> common = options.overrides;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const bool user_chose = std::any_of(common.begin(), common.end(),
                                      [](const std::string& o) { return o.rfind("lnt.parallel_updates=", 0) == 0; });
  if (!user_chose && static_cast<unsigned>(options.jobs) * 2 > cores) {
    common.push_back("lnt.parallel_updates=false");
    std::cout << "sweep: " << options.jobs << " runs at once on " << cores
              << " cores: each run updates its agents on one thread\n";
  }
  return common;
}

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

// How a planned run is made in this sitting, from what its folder holds.
// A folder of another config is an error: the sweep must not mix runs.
Job plan_job(PlannedRun run, const fs::path& out, const fs::path& self, bool overwrite) {
  Job job;
  const fs::path folder = out / run.name;
  std::vector<std::string> fresh = {self.string(), "train", run.config};
  fresh.insert(fresh.end(), run.overrides.begin(), run.overrides.end());
  std::error_code ec;
  if (overwrite || !fs::exists(folder, ec)) {
    job.start = Job::Start::fresh;
    job.argv = fresh;
    if (overwrite) job.argv.push_back("--overwrite");
  } else if (!fs::exists(folder / "config.toml", ec)) {
    job.start = Job::Start::restart;  // stopped before it wrote anything worth keeping
    job.argv = fresh;
    job.argv.push_back("--overwrite");
  } else {
    // the same run wherever the folder is reached from: output_dir is left out
    const auto resolved = [](ExperimentConfig config) {
      config.run.output_dir = ".";
      return to_toml(config);
    };
    const std::string planned = resolved(load_config(run.config, run.overrides));
    std::string saved;
    try {
      saved = resolved(load_config((folder / "config.toml").string()));
    } catch (const ConfigError& e) {
      throw UserError("run folder '" + folder.string() + "' holds a config lnt cannot read (" + e.what() +
                      "); give --overwrite to start its runs again, or another --out");
    }
    if (saved != planned)
      throw UserError("run folder '" + folder.string() + "' holds a run of another config: " +
                      first_difference(saved, planned) + "; give --overwrite to start its runs again, or another --out");
    std::optional<RunSummary> summary;
    if (fs::exists(folder / "summary.json", ec)) {
      try {
        summary = read_run_summary(folder);
      } catch (const UserError&) {  // unreadable: the run is made again, from its checkpoint if it has one
      }
    }
    if (summary && summary->status != "interrupted") {
      job.start = Job::Start::finished;
    } else if (fs::exists(folder / "checkpoints" / "trainer.json", ec)) {
      job.start = Job::Start::resume;
      job.argv = {self.string(), "train", "--resume", folder.string()};
      // a damaged latest checkpoint: the one before it; neither readable: the same seed from scratch
      job.fallbacks = {{self.string(), "train", "--resume", folder.string(), "--resume-previous"}, fresh};
      job.fallbacks.back().push_back("--overwrite");
    } else {
      job.start = Job::Start::restart;
      job.argv = fresh;
      job.argv.push_back("--overwrite");
    }
  }
  job.run = std::move(run);
  return job;
}

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // appended to: a resumed run's log keeps its first part
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // a process group of its own: a Ctrl-C reaches the sweep, which passes on one SIGTERM
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  return rc == 0 ? pid : -1;
}

void log_line(const fs::path& log_path, const std::string& line) {
  std::ofstream(log_path, std::ios::app) << "lnt sweep: " << line << "\n";
}

// Run the jobs that are not finished as child processes, `parallel` at a
// time; a resume refused for a damaged checkpoint tries the one before it,
// then starts its run again from scratch. A stop signal
// passes one SIGTERM to each running run and starts no more; should the sweep
// itself be killed, its runs get a SIGHUP ($LNT_PARENT_PID). Returns
// each job's exit code (0 for those finished before).
std::vector<int> run_pool(std::vector<Job>& jobs, int parallel, const fs::path& logs) {
  std::map<pid_t, size_t> running;
  std::vector<int> exit_codes(jobs.size(), 0);
  std::vector<size_t> queue;
  for (size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].start != Job::Start::finished) queue.push_back(i);
  size_t next = 0, finished = 0;
  const auto start = Clock::now();
  install_stop_handlers();
  setenv("LNT_PARENT_PID", std::to_string(getpid()).c_str(), 1);
  bool stopping = false;
  while (finished < queue.size()) {
    if (stop_signal() && !stopping) {
      // each running run stops after its episode, with its checkpoint and summary; none starts
      stopping = true;
      for (const auto& [pid, job] : running) kill(pid, SIGTERM);
      for (; next < queue.size(); ++next, ++finished) exit_codes[queue[next]] = 128 + stop_signal();
      std::cout << "sweep: stopped by signal " << stop_signal() << "; waiting for " << running.size()
                << " running runs to write their checkpoints (the same command continues the sweep)\n"
                << std::flush;
      if (running.empty()) break;
    }
    while (next < queue.size() && static_cast<int>(running.size()) < parallel) {
      const size_t i = queue[next++];
      const fs::path log = logs / (jobs[i].run.name + ".log");
      if (jobs[i].start == Job::Start::resume) log_line(log, "resuming from the last checkpoint");
      if (jobs[i].start == Job::Start::restart) log_line(log, "no checkpoint yet: starting the run again");
      const pid_t pid = spawn(jobs[i].argv, log);
      if (pid < 0) {
        exit_codes[i] = 127;
        ++finished;
      } else {
        running[pid] = i;
      }
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);  // polled, so that no signal waits behind it
    if (pid == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (pid < 0 && errno == EINTR) continue;
    if (pid < 0) break;
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t i = it->second;
    running.erase(it);
    exit_codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    Job& job = jobs[i];
    // exit 2: the checkpoint could not be read (not a full disk, exit 1, where starting again would lose it)
    if (exit_codes[i] == 2 && !stopping && !job.fallbacks.empty()) {
      const fs::path log = logs / (job.run.name + ".log");
      job.argv = std::move(job.fallbacks.front());
      job.fallbacks.erase(job.fallbacks.begin());
      const bool fresh = job.fallbacks.empty();
      log_line(log, "resuming failed (exit " + std::to_string(exit_codes[i]) + "): " +
                        (fresh ? "starting the run again" : "resuming from the previous checkpoint"));
      const pid_t again = spawn(job.argv, log);
      if (again >= 0) {
        running[again] = i;
        continue;
      }
      exit_codes[i] = 127;
    }
    ++finished;
    const double t = seconds_since(start);
    std::cout << "  [" << finished << "/" << queue.size() << "] " << job.run.name
              << (exit_codes[i] == 0  ? " done"
                  : stopping          ? " stopped (exit " + std::to_string(exit_codes[i]) + ")"
                                      : " FAILED (exit " + std::to_string(exit_codes[i]) + ", see log)")
              << " at " << std::fixed << std::setprecision(0) << t << " s\n"
              << std::flush;
  }
  return exit_codes;
}

// A cell's finished runs: their summaries and folder names, with its first planned run.
struct Cell {
  const PlannedRun* planned;
  std::vector<RunSummary> runs;
  std::vector<std::string> folders;
};

// The finished runs' summaries, by cell in the order planned.
struct Results {
  std::vector<Cell> cells;
  std::vector<std::string> run_folders;
  std::vector<std::string> missing;  // Runs that did not finish: stopped, failed.

  // The task a run solved: runs compare with the status quo of the same task and budget.
  static std::string task_of(const RunSummary& s) {
    std::string task = s.env + "|" + std::to_string(s.horizon) + "|" + std::to_string(s.total_steps);
    if (s.grid)
      for (const auto& row : s.grid->cells) task += "|" + row;
    return task;
  }
  // Mean hard resets of the status-quo cell of that task, 0 if there is none.
  double status_quo_resets(const std::string& task) const {
    for (const Cell& c : cells) {
      const RunSummary& first = c.runs.front();
      if (first.mode == "status_quo" && task_of(first) == task)
        return stat(values_of(c.runs, *find_run_metric("hard_resets"))).mean;
    }
    return 0.0;
  }
};

Results gather(const std::vector<Job>& jobs, const std::vector<int>& exit_codes, const fs::path& out,
               nlohmann::json& report) {
  Results r;
  for (size_t i = 0; i < jobs.size(); ++i) {
    const PlannedRun& run = jobs[i].run;
    const fs::path folder = out / run.name;
    std::optional<RunSummary> s;
    if (exit_codes[i] == 0 && fs::exists(folder / "summary.json")) s = read_run_summary(folder);
    if (!s || s->status == "failed" || s->status == "interrupted") {
      r.missing.push_back(run.name + (s ? " (" + s->status + ")" : ""));
      continue;
    }
    auto cell = std::find_if(r.cells.begin(), r.cells.end(), [&](const Cell& c) { return c.planned->cell == run.cell; });
    if (cell == r.cells.end()) cell = r.cells.insert(r.cells.end(), Cell{&run, {}, {}});
    cell->runs.push_back(*s);
    cell->folders.push_back(run.name);
    report["runs"].push_back(*s);
    r.run_folders.push_back(folder.string());
  }
  return r;
}

std::optional<double> vs_status_quo(const Results& r, const Cell& cell) {
  const std::vector<RunSummary>& runs = cell.runs;
  const double resets = stat(values_of(runs, *find_run_metric("hard_resets"))).mean;
  const double reference = r.status_quo_resets(Results::task_of(runs.front()));
  if (!(reference > 0)) return std::nullopt;
  return resets / reference - 1.0;
}

// A metric's column: its width, and a space at least after its title.
int column_width(const RunMetric& m) { return std::max(m.width, static_cast<int>(std::strlen(m.header)) + 1); }

nlohmann::json or_null(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

// One line per cell: mean +- sd over seeds of each metric; "vs s.quo"
// against the status-quo cell of the same task and budget, if there is one.
// Printed, and written to table.txt, NAME.csv and NAME.json.
std::string write_tables(const Sweep& sweep, const Results& r, const std::string& name, nlohmann::json& report) {
  std::vector<const RunMetric*> metrics;
  for (const auto& m : sweep.spec.metrics) metrics.push_back(find_run_metric(m));
  size_t width = 30;
  for (const Cell& c : r.cells) width = std::max(width, c.planned->cell.size() + 2);
  std::ostringstream table;
  std::ofstream csv(sweep.out / (name + ".csv"));
  table << std::left << std::setw(static_cast<int>(width)) << "config" << std::setw(6) << "runs" << std::setw(10)
        << "vs s.quo";
  csv << "config,runs";
  for (const GridAxis& axis : sweep.spec.grid) csv << ',' << axis.key;
  csv << ",hard_resets_vs_status_quo";
  for (const RunMetric* m : metrics) {
    table << std::setw(column_width(*m)) << m->header;
    csv << ',' << m->name << "_mean," << m->name << "_sd";
  }
  table << '\n';
  csv << '\n';
  report["cells"] = nlohmann::json::array();
  for (const Cell& cell_runs : r.cells) {
    const std::vector<RunSummary>& runs = cell_runs.runs;
    const PlannedRun& planned = *cell_runs.planned;
    const std::string& c = planned.cell;
    const std::optional<double> vs = vs_status_quo(r, cell_runs);
    std::ostringstream vs_text;
    if (vs) vs_text << std::fixed << std::setprecision(0) << 100.0 * *vs << "%";
    table << std::setw(static_cast<int>(width)) << c << std::setw(6) << runs.size() << std::setw(10)
          << (vs ? vs_text.str() : "-");
    csv << c << ',' << runs.size();
    nlohmann::json grid = nlohmann::json::object();
    for (const GridAxis& axis : sweep.spec.grid) {
      std::string label;
      for (const auto& [key, value] : planned.grid)
        if (key == axis.key) label = value;
      csv << ',' << label;
      if (!label.empty()) grid[axis.key] = label;
    }
    csv << ',' << (vs ? std::to_string(*vs) : "");
    nlohmann::json group{{"runs", runs.size()}, {"hard_resets_vs_status_quo", or_null(vs)}};
    nlohmann::json cell{{"cell", c},
                        {"config", planned.config_name},
                        {"baseline", planned.baseline},
                        {"env", runs.front().env},
                        {"mode", runs.front().mode},
                        {"grid", grid},
                        {"runs", cell_runs.folders},
                        {"hard_resets_vs_status_quo", or_null(vs)},
                        {"metrics", nlohmann::json::object()}};
    for (const RunMetric* m : metrics) {
      const std::vector<double> v = values_of(runs, *m);
      const Stat st = stat(v);
      table << std::setw(column_width(*m)) << (v.empty() ? "-" : format(st, m->precision));
      csv << ',' << (v.empty() ? "" : std::to_string(st.mean)) << ',' << (v.empty() ? "" : std::to_string(st.sd));
      group[std::string(m->name) + "_mean"] = v.empty() ? nlohmann::json() : nlohmann::json(st.mean);
      group[std::string(m->name) + "_sd"] = v.empty() ? nlohmann::json() : nlohmann::json(st.sd);
      cell["metrics"][m->name] = v.empty() ? nlohmann::json() : nlohmann::json{{"mean", st.mean}, {"sd", st.sd}, {"values", v}};
    }
    table << '\n';
    csv << '\n';
    report["groups"][c] = group;
    report["cells"].push_back(cell);
  }
  write_file_atomically(sweep.out / (name + ".json"), report.dump(2) + "\n");
  std::ofstream(sweep.out / "table.txt") << table.str();
  return table.str();
}

// What the experiment is, for experiment.json and the figures' titles.
nlohmann::json describe_json(const Sweep& sweep, const std::vector<Job>& jobs) {
  const ExperimentSpec& s = sweep.spec;
  nlohmann::json grid = nlohmann::json::array();
  for (const GridAxis& a : s.grid) grid.push_back({{"key", a.key}, {"values", a.labels}});
  nlohmann::json metrics = nlohmann::json::array();
  for (const auto& m : s.metrics) {
    const RunMetric* metric = find_run_metric(m);
    metrics.push_back({{"name", metric->name}, {"label", metric->header}, {"doc", metric->doc}});
  }
  int seeds = 0;
  for (const Job& job : jobs) seeds = std::max(seeds, job.run.seed + 1);
  int64_t steps = 0;
  if (!jobs.empty()) steps = load_config(jobs.front().run.config, jobs.front().run.overrides).run.total_steps;
  return {{"name", s.name},
          {"title", s.title},
          {"paper", s.paper},
          {"file", s.file.string()},
          {"tier", sweep.tier ? sweep.tier->name : ""},
          {"tier_description", sweep.tier ? sweep.tier->description : ""},
          {"seeds", seeds},
          {"total_steps", steps},
          {"grid", grid},
          {"metrics", metrics},
          {"trade_off", s.trade_off}};
}

// Each sitting of the sweep adds a line: the wall time of a tier spread over several sittings.
double record_sitting(const fs::path& out, double seconds, size_t ran, size_t planned) {
  const fs::path path = out / "sittings.csv";
  const bool fresh = !fs::exists(path);
  {
    std::ofstream csv(path, std::ios::app);
    if (fresh) csv << "ended_utc,wall_seconds,runs_made,runs_planned\n";
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    csv << stamp << ',' << std::fixed << std::setprecision(1) << seconds << ',' << ran << ',' << planned << '\n';
  }
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  double total = 0;
  while (std::getline(in, line)) {
    const auto a = line.find(','), b = line.find(',', a + 1);
    if (a != std::string::npos && b != std::string::npos) total += std::atof(line.substr(a + 1, b - a - 1).c_str());
  }
  return total;
}

void write_figures(const Sweep& sweep, const Results& r, const std::string& name) {
  if (r.run_folders.empty()) return;
  std::vector<std::string> args;
  if (sweep.from_file || !sweep.spec.grid.empty()) {
    args = {"--experiment", (sweep.out / (name + ".json")).string(), "--out", (sweep.out / "plots").string()};
  } else {
    args = r.run_folders;
    args.insert(args.end(), {"--out", (sweep.out / "plots").string(), "--compare-only"});
  }
  if (run_plot_script(args, std::cerr) == 0)
    std::cout << "\n" << (sweep.from_file ? "figures" : "comparison plots") << " in " << (sweep.out / "plots").string()
              << ", table in " << (sweep.out / "table.txt").string() << "\n";
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  const auto started = Clock::now();
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw UserError("cannot find the lnt binary itself: " + ec.message());
  const Sweep sweep = describe(options);
  // every run's exact config is checked, and every folder read, before anything starts
  std::vector<PlannedRun> planned =
      plan_runs(sweep.spec, sweep.tier ? &*sweep.tier : nullptr, thread_policy(options), sweep.out);
  std::stable_sort(planned.begin(), planned.end(),
                   [](const PlannedRun& a, const PlannedRun& b) { return a.seed < b.seed; });
  // one sweep at a time in an out folder: its runs' folders are read and written from here on
  const FolderLock lock(sweep.out, "lnt sweep");
  std::vector<Job> jobs;
  for (auto& run : planned) jobs.push_back(plan_job(std::move(run), sweep.out, self, options.overwrite));
  fs::create_directories(sweep.out / "logs", ec);
  if (ec) throw UserError("cannot create '" + sweep.out.string() + "': " + ec.message());

  size_t done = 0, resumed = 0;
  for (const Job& job : jobs) {
    done += job.start == Job::Start::finished;
    resumed += job.start == Job::Start::resume;
  }
  std::cout << "sweep: " << jobs.size() << " runs";
  if (sweep.from_file) std::cout << " of " << sweep.spec.name << " (tier " << sweep.tier->name << ")";
  if (done || resumed) std::cout << ", " << done << " finished before, " << resumed << " to resume";
  std::cout << ", " << options.jobs << " at a time, in " << sweep.out.string() << " (logs in "
            << (sweep.out / "logs").string() << ")\n"
            << std::flush;
  std::vector<int> exit_codes = run_pool(jobs, options.jobs, sweep.out / "logs");

  const std::string name = sweep.from_file ? "experiment" : "sweep";
  nlohmann::json report{{"runs", nlohmann::json::array()}, {"groups", nlohmann::json::object()}};
  if (sweep.from_file || !sweep.spec.grid.empty()) report["experiment"] = describe_json(sweep, jobs);
  const double seconds = seconds_since(started);
  const double total = record_sitting(sweep.out, seconds, jobs.size() - done, jobs.size());
  if (report.contains("experiment")) report["experiment"]["wall_seconds_all_sittings"] = total;
  const Results results = gather(jobs, exit_codes, sweep.out, report);
  std::cout << "\n" << write_tables(sweep, results, name, report);
  if (!sweep.spec.paper.empty()) std::cout << "paper: " << sweep.spec.paper << "\n";
  write_figures(sweep, results, name);
  if (sweep.from_file)
    std::cout << "wall time of this tier over all sittings: " << std::fixed << std::setprecision(0) << total
              << " s (" << (sweep.out / "sittings.csv").string() << ")\n";
  if (stop_signal()) return 128 + stop_signal();
  if (!results.missing.empty()) {
    std::cerr << "error: " << results.missing.size() << " runs did not finish (first: " << results.missing.front()
              << "); see their logs in " << (sweep.out / "logs").string() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace lnt::cli
