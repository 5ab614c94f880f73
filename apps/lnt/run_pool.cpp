// Child processes of a local sweep, and a Slurm task's single run.
#include "run_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/sweep/sweep_plan.hpp"

extern char** environ;

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log_path) {
  std::cout.flush();  // this process's lines first in a file or a pipe
  std::cerr.flush();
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

void log_start(const RunJob& job, const fs::path& log) {
  if (job.start == RunJob::Start::resume) log_line(log, "resuming from the last checkpoint");
  if (job.start == RunJob::Start::restart) log_line(log, "no checkpoint yet: starting the run again");
}

// `SELF train ...` of an attempt, for a child process.
std::vector<std::string> train_argv(const fs::path& self, const RunAttempt& attempt) {
  std::vector<std::string> argv = {self.string()};
  const std::vector<std::string> arguments = train_arguments(attempt);
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return argv;
}

std::string fallback_line(int exit_code, bool fresh) {
  return "resuming failed (exit " + std::to_string(exit_code) +
         "): " + (fresh ? "starting the run again" : "resuming from the previous checkpoint");
}

}  // namespace

namespace {

// The child processes of one local sweep: at most `parallel` at once, in the jobs' order; a run whose
// checkpoint could not be read (exit 2) is tried again with its next attempt.
class Pool {
 public:
  Pool(std::vector<RunJob>& jobs, int parallel, const fs::path& logs, size_t* started)
      : jobs_(jobs),
        parallel_(parallel),
        logs_(logs),
        started_(started),
        self_(own_executable()),
        exit_codes_(jobs.size(), 0),
        attempt_(jobs.size(), 0) {
    if (self_.empty()) throw UserError("cannot find the lnt binary itself (/proc/self/exe)");
    for (size_t i = 0; i < jobs.size(); ++i)
      if (jobs[i].start != RunJob::Start::finished) queue_.push_back(i);
    if (started_) *started_ = 0;
  }

  std::vector<int> run() {
    install_stop_handlers();
    setenv("LNT_PARENT_PID", std::to_string(getpid()).c_str(), 1);
    while (finished_ < queue_.size()) {
      if (stop_signal() && !stopping_ && !stop_all()) break;
      start_due();
      if (running_.empty()) continue;
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);  // polled, so that no signal waits behind it
      if (pid == 0) {
        report_progress();
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        continue;
      }
      if (pid < 0 && errno == EINTR) continue;
      if (pid < 0) break;
      const auto it = running_.find(pid);
      if (it == running_.end()) continue;
      const size_t i = it->second;
      running_.erase(it);
      exit_codes_[i] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      if (!retried(i)) ended(i);
    }
    return exit_codes_;
  }

 private:
  fs::path log_of(size_t i) const { return SweepFolder::log_in(logs_, jobs_[i].run.name); }

  // Each running run stops after its episode, with its checkpoint and summary; none starts.
  // Returns whether runs are left to wait for.
  bool stop_all() {
    stopping_ = true;
    for (const auto& [pid, job] : running_) kill(pid, SIGTERM);
    for (; next_ < queue_.size(); ++next_, ++finished_) exit_codes_[queue_[next_]] = 128 + stop_signal();
    std::cout << "sweep: stopped by signal " << stop_signal() << "; waiting for " << running_.size()
              << " running runs to write their checkpoints (the same command continues the sweep)\n"
              << std::flush;
    return !running_.empty();
  }

  void start_due() {
    while (next_ < queue_.size() && static_cast<int>(running_.size()) < parallel_) {
      const size_t i = queue_[next_++];
      log_start(jobs_[i], log_of(i));
      const pid_t pid = spawn(train_argv(self_, jobs_[i].attempts.front()), log_of(i));
      if (pid < 0) {
        exit_codes_[i] = 127;
        ++finished_;
      } else {
        running_[pid] = i;
        if (started_) ++*started_;
        // where it starts (a resumed run: its checkpoint's steps), for its rate
        first_seen_[i] = {std::max<int64_t>(0, steps_done(logs_.parent_path() / jobs_[i].run.name)),
                          seconds_since(start_)};
      }
    }
  }

  // Exit 2: the checkpoint could not be read (not a full disk, exit 1, where starting again would lose
  // it). Returns whether the run's next attempt was started.
  bool retried(size_t i) {
    if (exit_codes_[i] != 2 || stopping_ || attempt_[i] + 1 >= jobs_[i].attempts.size()) return false;
    ++attempt_[i];
    log_line(log_of(i), fallback_line(exit_codes_[i], attempt_[i] + 1 == jobs_[i].attempts.size()));
    const pid_t again = spawn(train_argv(self_, jobs_[i].attempts[attempt_[i]]), log_of(i));
    if (again < 0) {
      exit_codes_[i] = 127;
      return false;
    }
    running_[again] = i;
    return true;
  }

  // Every 10 s to a terminal (60 s to a file or pipe), one line: each running run's env steps,
  // its rate since this sitting first saw it, and the time left, its own and the sweep's.
  void report_progress() {
    const double now = seconds_since(start_);
    if (now < next_report_) return;
    next_report_ = now + (isatty(STDOUT_FILENO) ? 10.0 : 60.0);
    std::ostringstream line;
    double rate_sum = 0.0, steps_left = 0.0;
    for (const auto& [pid, i] : running_) {
      const int64_t done = steps_done(logs_.parent_path() / jobs_[i].run.name);
      if (done < 0) continue;
      const auto first = first_seen_.try_emplace(i, std::pair{done, now}).first;
      // a folder that held an older run (--overwrite) may start above where this one is
      const double rate =
          now > first->second.second ? std::max(0.0, (done - first->second.first) / (now - first->second.second)) : 0;
      const int64_t total = total_steps(i);
      rate_sum += rate;
      steps_left += static_cast<double>(std::max<int64_t>(0, total - done));
      line << "; " << jobs_[i].run.name << " " << done << "/" << total;
      if (rate > 0)
        line << " (" << std::fixed << std::setprecision(0) << rate << " steps/s, "
             << duration(static_cast<double>(std::max<int64_t>(0, total - done)) / rate) << " left)";
    }
    if (line.str().empty()) return;
    for (size_t k = next_; k < queue_.size(); ++k) steps_left += static_cast<double>(total_steps(queue_[k]));
    std::cout << "  sweep at " << std::fixed << std::setprecision(0) << now << " s: " << ended_ << "/" << queue_.size()
              << " ended" << line.str();
    if (rate_sum > 0) std::cout << "; about " << duration(steps_left / rate_sum) << " left in all";
    std::cout << "\n" << std::flush;
  }

  // "42 s", "17 min", "3.2 h".
  static std::string duration(double seconds) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(0);
    if (seconds < 120)
      o << seconds << " s";
    else if (seconds < 7200)
      o << seconds / 60 << " min";
    else
      o << std::setprecision(1) << seconds / 3600 << " h";
    return o.str();
  }

  // The run's budget, from its config (read once).
  int64_t total_steps(size_t i) {
    auto it = total_steps_.find(i);
    if (it == total_steps_.end()) {
      const PlannedRun& run = jobs_[i].run;
      int64_t total = 0;
      try {
        total = total_steps_of(run);
      } catch (const UserError&) {  // told by the run itself
      }
      it = total_steps_.emplace(i, total).first;
    }
    return it->second;
  }

  void ended(size_t i) {
    ++finished_;
    ++ended_;
    const int code = exit_codes_[i];
    std::cout << "  [" << ended_ << "/" << queue_.size() << "] " << jobs_[i].run.name
              << (code == 0   ? " done"
                  : stopping_ ? " stopped (exit " + std::to_string(code) + ")"
                              : " FAILED (exit " + std::to_string(code) + ", see log)")
              << " at " << std::fixed << std::setprecision(0) << seconds_since(start_) << " s\n"
              << std::flush;
  }

  std::vector<RunJob>& jobs_;
  const int parallel_;
  const fs::path logs_;
  size_t* started_;
  const fs::path self_;
  std::vector<int> exit_codes_;
  std::vector<size_t> attempt_;
  std::vector<size_t> queue_;  // The jobs to make, in order.
  std::map<pid_t, size_t> running_;
  size_t next_ = 0, finished_ = 0, ended_ = 0;  // finished: ended or never started; ended: ran and ended
  bool stopping_ = false;
  const Clock::time_point start_ = Clock::now();
  double next_report_ = 10.0;                                // Seconds since start_ of the next progress line.
  std::map<size_t, std::pair<int64_t, double>> first_seen_;  // Per job: its steps and the time it started.
  std::map<size_t, int64_t> total_steps_;
};

}  // namespace

std::vector<int> run_pool(std::vector<RunJob>& jobs, int parallel, const fs::path& logs, size_t* started) {
  return Pool(jobs, parallel, logs, started).run();
}

int run_in_process(const RunJob& job, const fs::path& log) {
  if (job.start == RunJob::Start::finished) return 0;
  log_start(job, log);
  for (size_t a = 0; a < job.attempts.size(); ++a) {
    try {
      // stopped before a time limit, the time left is the checkpoint's: plots come with the run's end
      TrainOptions attempt;
      static_cast<RunAttempt&>(attempt) = job.attempts[a];
      attempt.plots_when_stopped = false;
      return run_train(attempt);
    } catch (const UserError& e) {
      // as a child's exit 2 in run_pool: the next attempt, if there is one
      if (a + 1 == job.attempts.size() || stop_signal()) throw;
      std::cerr << "error: " << e.what() << "\n";
      log_line(log, fallback_line(2, a + 2 == job.attempts.size()));
    }
  }
  return 0;
}

}  // namespace lnt::cli
