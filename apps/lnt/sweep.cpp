// `lnt sweep` and `lnt demo`: run configs, or an experiment file's grid at one
// budget tier, over seeds; skip the runs already finished and resume the
// interrupted ones from their checkpoints; then print a comparison table and
// write it with figures. The runs are child processes here (run_pool.hpp) or
// one Slurm job array (slurm_backend.hpp); `--status` and `--collect` read
// the folder of either, and `--task` is what a Slurm array task runs.
#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lnt/config/config_loader.hpp"
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/run/runtime.hpp"
#include "run_pool.hpp"
#include "slurm_backend.hpp"
#include "sweep_plan.hpp"
#include "lnt/sweep/sweep_report.hpp"

namespace lnt::cli {
namespace fs = std::filesystem;

std::string bundled_config_dir() {
  std::error_code ec;
  const fs::path exe = own_executable();
  const fs::path beside = exe.parent_path().parent_path() / "share" / "lnt" / "configs";
  if (!exe.empty() && fs::exists(beside, ec)) return beside.string();
  return "configs";
}

namespace {

std::vector<Job> plan_jobs(const Sweep& sweep, bool overwrite) {
  std::vector<Job> jobs;
  for (const PlannedRun& run : sweep.runs) jobs.push_back(plan_job(run, sweep.out, overwrite));
  return jobs;
}

std::string describe_start(const Sweep& sweep, const std::vector<Job>& jobs) {
  size_t done = 0, resumed = 0;
  for (const Job& job : jobs) {
    done += job.start == Job::Start::finished;
    resumed += job.start == Job::Start::resume;
  }
  std::ostringstream s;
  s << "sweep: " << jobs.size() << " runs";
  if (sweep.from_file) s << " of " << sweep.spec.name << " (tier " << sweep.tier->name << ")";
  if (done || resumed) s << ", " << done << " finished before, " << resumed << " to resume";
  return s.str();
}

size_t finished_count(const std::vector<Job>& jobs) {
  return static_cast<size_t>(std::count_if(jobs.begin(), jobs.end(),
                                           [](const Job& j) { return j.start == Job::Start::finished; }));
}

int report_missing(const Sweep& sweep, const std::vector<std::string>& missing) {
  if (missing.empty()) return 0;
  std::cerr << "error: " << missing.size() << " runs did not finish (first: " << missing.front() << "); see their logs in "
            << SweepFolder(sweep.out).logs().string() << "\n";
  return 1;
}

// Runs as child processes of this sweep, `jobs` at a time.
int run_local(Sweep& sweep, const SweepOptions& options) {
  const auto started = Clock::now();
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::vector<std::string> overrides = thread_policy(options.overrides, double(cores) / options.jobs);
  if (overrides.size() > options.overrides.size())
    std::cout << "sweep: " << options.jobs << " runs at once on " << cores
              << " cores: each run updates its agents on one thread\n";
  // every run's exact config is checked, and every folder read, before anything starts
  plan_sweep(sweep, overrides);
  // one sweep at a time in an out folder: its runs' folders are read and written from here on
  const FolderLock lock(sweep.out, "lnt sweep");
  check_plan_folder(sweep, options.overwrite);
  std::vector<Job> jobs = plan_jobs(sweep, options.overwrite);
  std::error_code ec;
  fs::create_directories(SweepFolder(sweep.out).logs(), ec);
  if (ec) throw UserError("cannot create '" + sweep.out.string() + "': " + ec.message());
  write_plan(sweep, options, "local");
  size_t started_now = 0;  // the runs this sitting made (a stop starts no more)
  std::cout << describe_start(sweep, jobs) << ", " << options.jobs << " at a time, in " << sweep.out.string()
            << " (logs in " << SweepFolder(sweep.out).logs().string() << ")\n"
            << std::flush;
  const std::vector<int> exit_codes = run_pool(jobs, options.jobs, SweepFolder(sweep.out).logs(), &started_now);
  const double total = record_sitting(sweep.out, seconds_since(started), started_now, jobs.size());
  const std::vector<std::string> missing = report_sweep(sweep, &exit_codes, total);
  if (sweep.from_file)
    std::cout << "wall time of this tier over all sittings: " << std::fixed << std::setprecision(0) << total
              << " s (" << SweepFolder(sweep.out).sittings().string() << ")\n";
  if (stop_signal()) return 128 + stop_signal();
  return report_missing(sweep, missing);
}

// The unfinished runs as one Slurm job array; once all are finished, the table.
int run_on_slurm(Sweep& sweep, const SweepOptions& options) {
  const SlurmOptions slurm = slurm_options_of(sweep, options);
  check_slurm_submission(sweep, slurm);
  plan_sweep(sweep, thread_policy(options.overrides, slurm.cpus()));
  const FolderLock lock(sweep.out, "lnt sweep --backend slurm");
  check_plan_folder(sweep, options.overwrite);
  const std::vector<std::string> queued = slurm_jobs_in_queue(sweep.out);
  if (!queued.empty())
    throw UserError("job " + queued.front() + " of this sweep is still in the queue: see `lnt sweep --status " +
                    sweep.out.string() + "`, and wait for it or scancel it before submitting again");
  std::vector<fs::path> replaced;  // --overwrite: their runs start again
  if (options.overwrite)
    for (const PlannedRun& run : sweep.runs) {
      const fs::path folder = sweep.out / run.name;
      std::error_code ec;
      if (!fs::exists(folder, ec)) continue;
      if (FolderLock::is_held(folder))
        throw UserError("run folder '" + folder.string() + "' is in use by a running run: nothing was submitted");
      replaced.push_back(folder);
    }
  const std::vector<Job> jobs = plan_jobs(sweep, options.overwrite);
  write_plan(sweep, options, "slurm");
  std::cout << describe_start(sweep, jobs) << ", in " << sweep.out.string() << "\n";
  if (finished_count(jobs) < jobs.size()) return submit_to_slurm(sweep, slurm, jobs, replaced);
  std::cout << "sweep: every run is finished: nothing to submit\n";
  return report_missing(sweep, report_sweep(sweep, nullptr, std::nullopt));
}

// One run of the sweep in `out`, in this process: what a Slurm array task runs.
int run_task(const SweepOptions& options) {
  if (options.out.empty()) throw UserError("--task needs --out, the sweep's folder");
  const Sweep sweep = read_plan(options.out);
  if (options.task >= static_cast<int>(sweep.runs.size()))
    throw UserError("--task " + std::to_string(options.task) + ": the sweep in '" + options.out + "' has " +
                    std::to_string(sweep.runs.size()) + " runs (0 to " + std::to_string(sweep.runs.size() - 1) + ")");
  const Job job = plan_job(sweep.runs[options.task], sweep.out, false);
  const fs::path log = SweepFolder(sweep.out).log_of(job.run.name);
  static const char* starts[] = {"starts", "resumes from its last checkpoint", "starts again", "finished before"};
  std::cout << "lnt: task " << options.task << " is run " << job.run.name << ", which "
            << starts[static_cast<int>(job.start)] << "; its log: " << log.string() << "\n"
            << std::flush;
  if (job.start == Job::Start::finished) return 0;
  // the run's log in the same place as a local sweep's
  std::error_code ec;
  fs::create_directories(log.parent_path(), ec);
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw UserError("cannot open the log '" + log.string() + "'");
  std::fflush(stderr);
  ::dup2(fd, STDOUT_FILENO);
  ::dup2(fd, STDERR_FILENO);
  ::close(fd);
  unsetenv("LNT_PARENT_PID");  // its parent is the batch script, not a sweep
  return run_in_process(job, log);
}


// Where a planned run stands, as `--status` tells it; the summary line counts them in this order.
enum class RunState { finished, running, pending, interrupted, failed, not_started, damaged };
constexpr std::array<const char*, 7> kRunStateNames{"finished", "running",     "pending", "interrupted",
                                                    "failed",   "not started", "damaged"};
const char* to_string(RunState s) { return kRunStateNames[static_cast<size_t>(s)]; }

// A run's state from its folder (summary, checkpoint, lock) and, when it was submitted, its Slurm state.
RunState run_state(const fs::path& folder, const std::optional<RunSummary>& summary, const std::string& slurm_state) {
  std::error_code ec;
  // a summary that cannot be read (cut short, edited) is told as such, not as a run to resume
  if (!summary && fs::exists(RunFolder(folder).summary(), ec) && !FolderLock::is_held(folder) && slurm_state.empty())
    return RunState::damaged;
  if (summary && summary->status == RunStatus::failed) return RunState::failed;
  if (summary && summary->status != RunStatus::interrupted) return RunState::finished;
  if (slurm_state == "RUNNING" || slurm_state == "COMPLETING" || FolderLock::is_held(folder)) return RunState::running;
  if (slurm_state == "PENDING" || slurm_state == "REQUEUED" || slurm_state == "CONFIGURING" ||
      slurm_state == "REQUEUE_HOLD" || slurm_state == "SUSPENDED")
    return RunState::pending;
  if (summary || RunFolder(folder).has_checkpoint()) return RunState::interrupted;
  if (!slurm_state.empty() && slurm_state != "COMPLETED") return RunState::failed;  // ended (sacct) without a checkpoint
  return fs::exists(folder, ec) ? RunState::interrupted : RunState::not_started;
}

// The run's summary if its folder has a readable one.
std::optional<RunSummary> summary_in(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(RunFolder(folder).summary(), ec)) return std::nullopt;
  try {
    return read_run_summary(folder);
  } catch (const UserError&) {
    return std::nullopt;  // unreadable: told as a run that did not finish
  }
}

// Each run's state, from its folder and from the queue.
int show_status(const fs::path& dir) {
  std::string backend;
  const Sweep sweep = read_plan(dir, &backend);
  // asked whenever the folder's runs were ever submitted, whichever backend planned it last
  const std::map<int, QueuedTask> tasks = slurm_tasks(dir);
  if (!tasks.empty()) backend = "slurm";
  std::array<int, kRunStateNames.size()> counts{};
  size_t width = 4;
  for (const PlannedRun& run : sweep.runs) width = std::max(width, run.name.size() + 2);
  std::cout << std::left << std::setw(static_cast<int>(width)) << "run" << std::setw(13) << "state" << std::setw(20)
            << "env steps" << (backend == "slurm" ? "slurm task" : "") << "\n";
  for (size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& run = sweep.runs[i];
    const fs::path folder = dir / run.name;
    const auto task = tasks.find(static_cast<int>(i));
    const bool queued = task != tasks.end();
    const std::string slurm_state = queued ? task->second.state : "";
    const RunState state = run_state(folder, summary_in(folder), slurm_state);
    ++counts[static_cast<size_t>(state)];
    const int64_t done = steps_done(folder);
    const int64_t total = load_run_settings(run.config, run.overrides).total_steps;
    std::string slurm;
    if (queued) slurm = task->second.id + " " + slurm_state + (task->second.reason.empty() ? "" : " (" + task->second.reason + ")");
    std::cout << std::setw(static_cast<int>(width)) << run.name << std::setw(13) << to_string(state) << std::setw(20)
              << ((done < 0 ? std::string("-") : std::to_string(done)) + " / " + std::to_string(total)) << slurm
              << "\n";
  }
  std::cout << sweep.runs.size() << " runs:";
  bool first = true;
  for (size_t s = 0; s < counts.size(); ++s)
    if (counts[s]) {
      std::cout << (first ? " " : ", ") << counts[s] << " " << kRunStateNames[s];
      first = false;
    }
  std::cout << "\n";
  return 0;
}

// Whether the sweep's folder holds a report (NAME.json) of every one of its runs.
bool holds_every_run(const Sweep& sweep) {
  std::ifstream in(SweepFolder(sweep.out).report_json(sweep.report_name()));
  if (!in) return false;
  const nlohmann::json report = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  return report.is_object() && report.contains("runs") && report["runs"].size() == sweep.runs.size();
}

// The table and figures of the sweep in `dir`, from its run folders.
int collect(const fs::path& dir) {
  Sweep sweep = read_plan(dir);
  const FolderLock lock(sweep.out, "lnt sweep --collect");
  // a table of every run is not replaced by one of some of them (one of some runs is, as they finish)
  std::vector<std::string> unfinished;
  if (holds_every_run(sweep))
    for (const PlannedRun& run : sweep.runs)
      if (const RunState state = run_state(dir / run.name, summary_in(dir / run.name), ""); state != RunState::finished)
        unfinished.push_back(run.name + " (" + to_string(state) + ")");
  const double total = sittings_total(sweep.out);
  if (!unfinished.empty()) {
    // the table of the runs that are finished goes beside the complete one, in partial/
    const fs::path partial = sweep.out / "partial";
    std::error_code ec;
    fs::create_directories(partial, ec);
    if (ec) throw IoError("cannot create '" + partial.string() + "': " + ec.message());
    report_sweep(sweep, nullptr, total > 0 ? std::optional<double>(total) : std::nullopt, /*figures=*/false, partial);
    std::cerr << "error: " << unfinished.size() << " of " << sweep.runs.size() << " runs are not finished:";
    for (const auto& name : unfinished) std::cerr << " " << name;
    std::cerr << "\nthe table, headline, JSON, CSV and figures of every run in " << dir.string()
              << " are kept as they are; the table of the finished runs is in " << partial.string()
              << "; `lnt sweep --status " << dir.string() << "` shows each run's state\n";
    return 1;
  }
  const std::vector<std::string> missing =
      report_sweep(sweep, nullptr, total > 0 ? std::optional<double>(total) : std::nullopt);
  if (missing.empty()) {
    std::error_code ec;
    fs::remove_all(sweep.out / "partial", ec);  // a table of fewer runs, from an earlier --collect
    return 0;
  }
  std::cerr << "error: " << missing.size() << " of " << sweep.runs.size() << " runs are not finished:";
  for (const auto& m : missing) std::cerr << " " << m;
  std::cerr << "\nthe table holds the others; `lnt sweep --status " << dir.string() << "` shows each run's state\n";
  return 1;
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  const int modes =
      !options.status.empty() + !options.collect.empty() + !options.archive.empty() + (options.task >= 0);
  if (modes > 1) throw UserError("give one of --status, --collect, --archive and --task");
  if (modes == 1 && !options.configs.empty())
    throw UserError("--status, --collect, --archive and --task read the sweep from its folder: give no config files");
  if (!options.into.empty() && options.archive.empty()) throw UserError("--into goes with --archive DIR");
  if (!options.status.empty()) return show_status(options.status);
  if (!options.collect.empty()) return collect(options.collect);
  if (!options.archive.empty()) {
    if (options.into.empty()) throw UserError("--archive DIR needs --into DEST (results/NAME, say)");
    const int copied = archive_sweep(options.archive, options.into);
    std::cout << "archived " << copied << " finished runs of " << options.archive << " into " << options.into
              << " (no checkpoints); `lnt sweep --collect " << options.into << "` rebuilds its tables\n";
    return 0;
  }
  if (options.task >= 0) return run_task(options);
  if (options.configs.empty())
    throw UserError("sweep needs config files or one experiment file (or --status DIR, --collect DIR)");
  Sweep sweep = describe_sweep(options);
  if (options.backend == "slurm") return run_on_slurm(sweep, options);
  return run_local(sweep, options);
}

}  // namespace lnt::cli
