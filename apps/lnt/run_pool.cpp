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
#include <thread>

#include "lnt/core/clock.hpp"
#include "lnt/core/error.hpp"
#include "lnt/experiment/runtime.hpp"

extern char** environ;

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {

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

void log_start(const Job& job, const fs::path& log) {
  if (job.start == Job::Start::resume) log_line(log, "resuming from the last checkpoint");
  if (job.start == Job::Start::restart) log_line(log, "no checkpoint yet: starting the run again");
}

std::string fallback_line(int exit_code, bool fresh) {
  return "resuming failed (exit " + std::to_string(exit_code) + "): " +
         (fresh ? "starting the run again" : "resuming from the previous checkpoint");
}

}  // namespace

std::vector<int> run_pool(std::vector<Job>& jobs, int parallel, const fs::path& logs, size_t* started) {
  const fs::path self = own_executable();
  if (self.empty()) throw UserError("cannot find the lnt binary itself (/proc/self/exe)");
  std::map<pid_t, size_t> running;
  std::vector<int> exit_codes(jobs.size(), 0);
  std::vector<size_t> attempt(jobs.size(), 0);
  std::vector<size_t> queue;
  for (size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].start != Job::Start::finished) queue.push_back(i);
  size_t next = 0, finished = 0, ended = 0;  // finished: ended or never started; ended: ran and ended
  if (started) *started = 0;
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
      log_start(jobs[i], log);
      const pid_t pid = spawn(train_argv(self, jobs[i].attempts.front()), log);
      if (pid < 0) {
        exit_codes[i] = 127;
        ++finished;
      } else {
        running[pid] = i;
        if (started) ++*started;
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
    if (exit_codes[i] == 2 && !stopping && attempt[i] + 1 < job.attempts.size()) {
      const fs::path log = logs / (job.run.name + ".log");
      ++attempt[i];
      log_line(log, fallback_line(exit_codes[i], attempt[i] + 1 == job.attempts.size()));
      const pid_t again = spawn(train_argv(self, job.attempts[attempt[i]]), log);
      if (again >= 0) {
        running[again] = i;
        continue;
      }
      exit_codes[i] = 127;
    }
    ++finished;
    ++ended;
    const double t = seconds_since(start);
    std::cout << "  [" << ended << "/" << queue.size() << "] " << job.run.name
              << (exit_codes[i] == 0  ? " done"
                  : stopping          ? " stopped (exit " + std::to_string(exit_codes[i]) + ")"
                                      : " FAILED (exit " + std::to_string(exit_codes[i]) + ", see log)")
              << " at " << std::fixed << std::setprecision(0) << t << " s\n"
              << std::flush;
  }
  return exit_codes;
}

int run_in_process(const Job& job, const fs::path& log) {
  if (job.start == Job::Start::finished) return 0;
  log_start(job, log);
  for (size_t a = 0; a < job.attempts.size(); ++a) {
    try {
      // stopped before a time limit, the time left is the checkpoint's: plots come with the run's end
      TrainOptions attempt = job.attempts[a];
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
