// `lnt sweep` and `lnt demo`: run configs over seeds as child processes, a few
// at a time, then print a comparison table and write it with comparison plots.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <thread>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/experiment/run_summary.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/experiment/experiment.hpp"
#include "lnt/experiment/run_folder.hpp"
#include "lnt/experiment/runtime.hpp"

extern char** environ;

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {

struct Job {
  std::string group;  // Config stem.
  int seed = 0;
  std::string name;   // Run folder name.
  std::vector<std::string> argv;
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

// A value as a TOML basic string, so that an override keeps it a string
// whatever it looks like ("2024-06-01", "10", "true").
std::string toml_string(const std::string& value) {
  std::string out = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// A per-run figure the comparison table reports; nullopt where it does not apply.
struct Metric {
  std::string name;    // Key in sweep.json and sweep.csv.
  std::string header;  // Column title of the table.
  int precision;
  int width;
  std::function<std::optional<double>(const RunSummary& summary)> value;
};

std::optional<double> hard_resets(const RunSummary& s) { return static_cast<double>(s.counters.hard_resets); }

const std::vector<Metric>& metrics() {
  using S = const RunSummary&;
  static const std::vector<Metric> list{
      {"hard_resets", "hard resets", 1, 18, hard_resets},
      {"hard_resets_per_episode", "per episode", 2, 14, [](S s) { return s.hard_resets_per_episode(); }},
      {"early_aborts", "early aborts", 1, 18, [](S s) { return static_cast<double>(s.counters.early_aborts); }},
      {"irreversible_visits", "irreversible", 1, 16,
       [](S s) { return static_cast<double>(s.counters.irreversible_visits); }},
      {"eval_success", "eval success", 2, 14, [](S s) { return s.final_eval.success_rate; }},
      {"eval_return", "eval return", 1, 16, [](S s) { return s.final_eval.mean_return; }},
      {"reward_per_step", "reward/step", 3, 16, [](S s) { return s.lifetime_reward_per_step; }},
      {"fraction_aborts_next_to_absorbing", "aborts near abs.", 2, 16,
       [](S s) -> std::optional<double> {
         if (!s.grid || s.counters.early_aborts == 0) return std::nullopt;
         return s.grid->fraction_aborts_next_to_absorbing;
       }},
  };
  return list;
}

std::vector<double> values_of(const std::vector<RunSummary>& summaries,
                              const std::function<std::optional<double>(const RunSummary&)>& value) {
  std::vector<double> out;
  for (const auto& s : summaries)
    if (const auto v = value(s)) out.push_back(*v);
  return out;
}

pid_t spawn(const Job& job, const fs::path& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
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

}  // namespace

std::string bundled_config_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path beside = exe.parent_path().parent_path() / "share" / "lnt" / "configs";
  if (!ec && fs::exists(beside, ec)) return beside.string();
  return "configs";
}

namespace {

// Two threads per run pay only while a core is free for each: with more runs
// at once, every hand-off between them waits for the scheduler. Returns the
// overrides every run gets.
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

// Every config x seed as one `lnt train` job, each exact config validated
// before anything starts.
std::vector<Job> plan_jobs(const SweepOptions& options, const std::vector<std::string>& common,
                           const fs::path& self) {
  std::vector<Job> jobs;
  std::vector<std::string> groups_seen;
  for (const auto& config : options.configs) {
    const std::string group = fs::path(config).stem().string();
    if (std::find(groups_seen.begin(), groups_seen.end(), group) != groups_seen.end())
      throw UserError("two configs are named '" + group + "'; their runs would share folders: rename one");
    groups_seen.push_back(group);
    for (int seed = 0; seed < options.seeds; ++seed) {
      Job job;
      job.group = group;
      job.seed = seed;
      job.name = group + "-seed" + std::to_string(seed);
      std::vector<std::string> overrides = common;
      overrides.insert(overrides.end(), {"run.seed=" + std::to_string(seed), "run.output_dir=" + toml_string(options.out),
                                         "run.name=" + toml_string(job.name)});
      load_config(config, overrides);
      job.argv = {self.string(), "train", config};
      job.argv.insert(job.argv.end(), overrides.begin(), overrides.end());
      if (options.overwrite) job.argv.push_back("--overwrite");
      jobs.push_back(std::move(job));
    }
  }
  return jobs;
}

// Run the jobs as child processes, `parallel` at a time; a stop signal
// passes one SIGTERM to each running run and starts no more. Returns each
// job's exit code.
std::vector<int> run_pool(const std::vector<Job>& jobs, int parallel, const fs::path& logs) {
  std::map<pid_t, size_t> running;
  std::vector<int> exit_codes(jobs.size(), -1);
  size_t next = 0, finished = 0;
  const auto start = std::chrono::steady_clock::now();
  install_stop_handlers();
  bool stopping = false;
  while (finished < jobs.size()) {
    if (stop_signal() && !stopping) {
      // each running run stops after its episode, with its checkpoint and summary; none starts
      stopping = true;
      for (const auto& [pid, job] : running) kill(pid, SIGTERM);
      finished += jobs.size() - next;
      next = jobs.size();
      std::cout << "sweep: stopped by signal " << stop_signal() << "; waiting for " << running.size()
                << " running runs to write their checkpoints (lnt train --resume continues each)\n"
                << std::flush;
      if (running.empty()) break;
    }
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      const pid_t pid = spawn(jobs[next], logs / (jobs[next].name + ".log"));
      if (pid < 0) {
        exit_codes[next] = 127;
        ++finished;
      } else {
        running[pid] = next;
      }
      ++next;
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
    ++finished;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "  [" << finished << "/" << jobs.size() << "] " << jobs[i].name
              << (exit_codes[i] == 0  ? " done"
                  : stopping          ? " stopped (exit " + std::to_string(exit_codes[i]) + ")"
                                      : " FAILED (exit " + std::to_string(exit_codes[i]) + ", see log)")
              << " at " << std::fixed << std::setprecision(0) << t << " s\n"
              << std::flush;
  }
  return exit_codes;
}

// The summaries of the finished runs, by config in the order given.
struct Results {
  std::vector<std::string> groups;
  std::map<std::string, std::vector<RunSummary>> by_group;
  std::vector<std::string> run_folders;
  bool all_ok = true;

  // The task a run solved: runs compare with the status quo of the same task and budget.
  static std::string task_of(const RunSummary& s) {
    std::string task = s.env + "|" + std::to_string(s.horizon) + "|" + std::to_string(s.total_steps);
    if (s.grid)
      for (const auto& row : s.grid->cells) task += "|" + row;
    return task;
  }
  // Mean hard resets of the status-quo config of that task, 0 if there is none.
  double status_quo_resets(const std::string& task) const {
    for (const auto& g : groups) {
      const RunSummary& first = by_group.at(g).front();
      if (first.mode == "status_quo" && task_of(first) == task) return stat(values_of(by_group.at(g), hard_resets)).mean;
    }
    return 0.0;
  }
};

Results gather(const std::vector<Job>& jobs, const std::vector<int>& exit_codes, const fs::path& out,
               nlohmann::json& report) {
  Results r;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (exit_codes[i] != 0 || !fs::exists(out / jobs[i].name / "summary.json")) {
      r.all_ok = false;
      continue;
    }
    const RunSummary s = read_run_summary(out / jobs[i].name);
    if (std::find(r.groups.begin(), r.groups.end(), jobs[i].group) == r.groups.end()) r.groups.push_back(jobs[i].group);
    r.by_group[jobs[i].group].push_back(s);
    report["runs"].push_back(s);
    r.run_folders.push_back((out / jobs[i].name).string());
  }
  return r;
}

// One line per config: mean +- sd over seeds of each metric; "vs s.quo"
// against the status-quo config of the same task and budget, if there is one.
// Printed, and written to table.txt, sweep.csv and sweep.json.
void write_tables(const Results& r, const fs::path& out, nlohmann::json& report) {
  std::ostringstream table;
  std::ofstream csv(out / "sweep.csv");
  table << std::left << std::setw(30) << "config" << std::setw(6) << "runs" << std::setw(10) << "vs s.quo";
  csv << "config,runs,hard_resets_vs_status_quo";
  for (const Metric& m : metrics()) {
    table << std::setw(m.width) << m.header;
    csv << ',' << m.name << "_mean," << m.name << "_sd";
  }
  table << '\n';
  csv << '\n';
  for (const auto& g : r.groups) {
    const std::vector<RunSummary>& runs = r.by_group.at(g);
    const double resets = stat(values_of(runs, hard_resets)).mean;
    const double reference = r.status_quo_resets(Results::task_of(runs.front()));
    const double vs = reference > 0 ? resets / reference - 1.0 : NAN;
    std::ostringstream vs_text;
    if (std::isfinite(vs)) vs_text << std::fixed << std::setprecision(0) << 100.0 * vs << "%";
    table << std::setw(30) << g << std::setw(6) << runs.size() << std::setw(10)
          << (std::isfinite(vs) ? vs_text.str() : "-");
    csv << g << ',' << runs.size() << ',' << (std::isfinite(vs) ? std::to_string(vs) : "");
    nlohmann::json group{{"runs", runs.size()},
                         {"hard_resets_vs_status_quo", std::isfinite(vs) ? nlohmann::json(vs) : nlohmann::json()}};
    for (const Metric& m : metrics()) {
      const std::vector<double> v = values_of(runs, m.value);
      const Stat st = stat(v);
      table << std::setw(m.width) << (v.empty() ? "-" : format(st, m.precision));
      csv << ',' << (v.empty() ? "" : std::to_string(st.mean)) << ',' << (v.empty() ? "" : std::to_string(st.sd));
      group[m.name + "_mean"] = v.empty() ? nlohmann::json() : nlohmann::json(st.mean);
      group[m.name + "_sd"] = v.empty() ? nlohmann::json() : nlohmann::json(st.sd);
    }
    table << '\n';
    csv << '\n';
    report["groups"][g] = group;
  }
  write_file_atomically(out / "sweep.json", report.dump(2) + "\n");
  std::cout << "\n" << table.str();
  std::ofstream(out / "table.txt") << table.str();
}

void write_comparison_plots(const Results& r, const fs::path& out) {
  if (r.run_folders.empty()) return;
  std::vector<std::string> args = r.run_folders;
  args.insert(args.end(), {"--out", (out / "plots").string(), "--compare-only"});
  if (run_plot_script(args, std::cerr) == 0)
    std::cout << "\ncomparison plots in " << (out / "plots").string() << ", table in " << (out / "table.txt").string()
              << "\n";
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw UserError("cannot find the lnt binary itself: " + ec.message());
  const std::vector<Job> jobs = plan_jobs(options, thread_policy(options), self);
  const fs::path out(options.out);
  fs::create_directories(out / "logs", ec);
  if (ec) throw UserError("cannot create '" + out.string() + "': " + ec.message());

  std::cout << "sweep: " << jobs.size() << " runs, " << options.jobs << " at a time, in " << out.string()
            << " (logs in " << (out / "logs").string() << ")\n"
            << std::flush;
  const std::vector<int> exit_codes = run_pool(jobs, options.jobs, out / "logs");

  nlohmann::json report{{"runs", nlohmann::json::array()}, {"groups", nlohmann::json::object()}};
  const Results results = gather(jobs, exit_codes, out, report);
  write_tables(results, out, report);
  write_comparison_plots(results, out);
  if (stop_signal()) return 128 + stop_signal();
  if (!results.all_ok) {
    std::cerr << "error: some runs failed; see their logs in " << (out / "logs").string() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace lnt::cli
