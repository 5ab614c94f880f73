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
#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_summary.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/sweep/run_job.hpp"
#include "lnt/sweep/run_state.hpp"
#include "lnt/sweep/sweep_archive.hpp"
#include "lnt/sweep/sweep_collect.hpp"
#include "lnt/sweep/sweep_plan.hpp"
#include "lnt/sweep/sweep_report.hpp"
#include "run_pool.hpp"
#include "slurm_backend.hpp"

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

std::string describe_start(const Sweep& sweep, const std::vector<RunJob>& jobs) {
  size_t done = 0, resumed = 0;
  for (const RunJob& job : jobs) {
    done += job.start == RunJob::Start::finished;
    resumed += job.start == RunJob::Start::resume;
  }
  std::ostringstream s;
  s << "sweep: " << jobs.size() << " runs";
  if (sweep.from_file) s << " of " << sweep.spec.name << " (tier " << sweep.tier->name << ")";
  if (done || resumed) s << ", " << done << " finished before, " << resumed << " to resume";
  return s.str();
}

size_t finished_count(const std::vector<RunJob>& jobs) {
  return static_cast<size_t>(
      std::count_if(jobs.begin(), jobs.end(), [](const RunJob& j) { return j.start == RunJob::Start::finished; }));
}

int report_missing(const Sweep& sweep, const std::vector<std::string>& missing) {
  if (missing.empty()) return 0;
  std::cerr << "error: " << missing.size() << " runs did not finish (first: " << missing.front()
            << "); see their logs in " << SweepFolder(sweep.out).logs().string() << "\n";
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
  std::vector<RunJob> jobs = plan_jobs(sweep.runs, sweep.out, options.overwrite);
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
  ReportOptions report;
  report.exit_codes = &exit_codes;
  report.wall_seconds = total;
  const std::vector<std::string> missing = report_sweep(sweep, std::cout, report);
  if (sweep.from_file)
    std::cout << "wall time of this tier over all sittings: " << std::fixed << std::setprecision(0) << total << " s ("
              << SweepFolder(sweep.out).sittings().string() << ")\n";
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
  const std::vector<RunJob> jobs = plan_jobs(sweep.runs, sweep.out, options.overwrite);
  write_plan(sweep, options, "slurm");
  std::cout << describe_start(sweep, jobs) << ", in " << sweep.out.string() << "\n";
  if (finished_count(jobs) < jobs.size()) return submit_to_slurm(sweep, slurm, jobs, replaced);
  std::cout << "sweep: every run is finished: nothing to submit\n";
  return report_missing(sweep, report_sweep(sweep, std::cout));
}

// One run of the sweep in `out`, in this process: what a Slurm array task runs.
int run_task(const SweepOptions& options) {
  if (options.out.empty()) throw UserError("--task needs --out, the sweep's folder");
  const Sweep sweep = read_plan(options.out);
  if (options.task >= static_cast<int>(sweep.runs.size()))
    throw UserError("--task " + std::to_string(options.task) + ": the sweep in '" + options.out.string() + "' has " +
                    std::to_string(sweep.runs.size()) + " runs (0 to " + std::to_string(sweep.runs.size() - 1) + ")");
  const RunJob job = plan_job(sweep.runs[options.task], sweep.out, false);
  const fs::path log = SweepFolder(sweep.out).log_of(job.run.name);
  static const char* starts[] = {"starts", "resumes from its last checkpoint", "starts again", "finished before"};
  std::cout << "lnt: task " << options.task << " is run " << job.run.name << ", which "
            << starts[static_cast<int>(job.start)] << "; its log: " << log.string() << "\n"
            << std::flush;
  if (job.start == RunJob::Start::finished) return 0;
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
    const int64_t total = total_steps_of(run);
    std::string slurm;
    if (queued)
      slurm =
          task->second.id + " " + slurm_state + (task->second.reason.empty() ? "" : " (" + task->second.reason + ")");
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

}  // namespace

int run_sweep(const SweepOptions& options) {
  const int modes = !options.status.empty() + !options.collect.empty() + !options.archive.empty() + (options.task >= 0);
  if (modes > 1) throw UserError("give one of --status, --collect, --archive and --task");
  if (modes == 1 && !options.configs.empty())
    throw UserError("--status, --collect, --archive and --task read the sweep from its folder: give no config files");
  if (!options.into.empty() && options.archive.empty()) throw UserError("--into goes with --archive DIR");
  if (!options.status.empty()) return show_status(options.status);
  if (!options.collect.empty()) return collect_sweep(options.collect, std::cout, std::cerr).complete() ? 0 : 1;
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
