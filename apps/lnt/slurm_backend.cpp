// sbatch, squeue and sacct for `lnt sweep --backend slurm` and `--status`.
#include "slurm_backend.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>

#include "lnt/core/error.hpp"
#include "lnt/run/folder_lock.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/runtime.hpp"
#include "lnt/sweep/sweep_report.hpp"

extern char** environ;

namespace lnt::cli {
namespace fs = std::filesystem;

namespace {

// A program on the PATH, or empty.
fs::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

struct CommandOutput {
  int code = 127;
  std::string out, err;
};

std::string read_all(int fd) {
  std::string text;
  char buffer[4096];
  ssize_t n;
  while ((n = ::read(fd, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<size_t>(n));
  return text;
}

// Run a program found on the PATH; its stdout through a pipe, its stderr through a file.
CommandOutput run_command(const std::vector<std::string>& argv) {
  CommandOutput result;
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return result;
  char err_name[] = "/tmp/lnt-command-XXXXXX";
  const int err_fd = ::mkostemp(err_name, O_CLOEXEC);
  if (err_fd >= 0) ::unlink(err_name);  // gone with its descriptor, however this process ends
  std::cout.flush();                    // this process's lines first in a file or a pipe
  std::cerr.flush();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  if (err_fd >= 0) posix_spawn_file_actions_adddup2(&actions, err_fd, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (rc == 0) {
    result.out = read_all(pipe_fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  ::close(pipe_fds[0]);
  if (err_fd >= 0) {
    ::lseek(err_fd, 0, SEEK_SET);
    result.err = read_all(err_fd);
    ::close(err_fd);
  }
  return result;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

fs::path jobs_file(const fs::path& out) { return out / "slurm" / "jobs.csv"; }

// The ids of the jobs submitted for this sweep, oldest first.
std::vector<std::string> submitted_jobs(const fs::path& out) {
  std::ifstream in(jobs_file(out));
  std::vector<std::string> ids;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream fields(line);
    std::string stamp, id;
    if (std::getline(fields, stamp, ',') && std::getline(fields, id, ',') && !id.empty()) ids.push_back(id);
  }
  return ids;
}

std::string joined(const std::vector<std::string>& items, char separator) {
  std::string text;
  for (const auto& item : items) text += (text.empty() ? "" : std::string(1, separator)) + item;
  return text;
}

// "1234_5" -> 5; -1 for a line that is not an array task.
int array_index(const std::string& id) {
  const auto underscore = id.find('_');
  if (underscore == std::string::npos) return -1;
  const std::string index = id.substr(underscore + 1);
  if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos) return -1;
  return std::atoi(index.c_str());
}

// Array indices as sbatch's --array list: 0-3,5,7-8.
std::string array_list(const std::vector<int>& indices) {
  std::string list;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    list += (list.empty() ? "" : ",") + std::to_string(indices[i]);
    if (j > i) list += "-" + std::to_string(indices[j]);
    i = j + 1;
  }
  return list;
}

}  // namespace

SlurmOptions slurm_options_of(const Sweep& sweep, const SweepOptions& options) {
  SlurmOptions slurm = sweep.spec.slurm;
  if (sweep.tier) slurm.merge(sweep.tier->slurm);
  slurm.merge(options.slurm);
  return slurm;
}

void check_slurm_submission(const Sweep& sweep, const SlurmOptions& slurm) {
  check_slurm_options(slurm, "--slurm-");
  for (const char* tool : {"sbatch", "squeue", "scontrol"})
    if (find_on_path(tool).empty())
      throw UserError(std::string("--backend slurm: no ") + tool +
                      " on the PATH; run on a Slurm login node, or without --backend slurm");
  if (!sweep.out.is_absolute())
    throw UserError("--backend slurm: the out folder '" + sweep.out.string() +
                    "' is relative, and a task starts elsewhere: give --out an absolute path on a filesystem "
                    "that every node mounts");
  // #SBATCH lines end at a space, and sbatch expands % in --output
  const std::string text = sweep.out.string();
  if (text.find_first_of("'\n\"$`\\% \t") != std::string::npos)
    throw UserError("--backend slurm: the out folder '" + text +
                    "' has spaces, quotes, % or shell characters in its name, which a job script cannot hold");
  const fs::path self = own_executable();
  if (self.empty() || self.string().find_first_of("'\n") != std::string::npos)
    throw UserError("--backend slurm: the lnt binary's path cannot go into a job script");
}

int submit_to_slurm(const Sweep& sweep, const SlurmOptions& slurm, const std::vector<RunJob>& jobs,
                    const std::vector<fs::path>& replaced) {
  std::vector<int> unfinished;
  for (size_t i = 0; i < jobs.size(); ++i)
    if (jobs[i].start != RunJob::Start::finished) unfinished.push_back(static_cast<int>(i));
  std::error_code ec;
  const fs::path self = own_executable();
  const fs::path dir = sweep.out / "slurm";
  fs::create_directories(dir, ec);
  fs::create_directories(SweepFolder(sweep.out).logs(), ec);
  if (ec) throw UserError("cannot create '" + dir.string() + "': " + ec.message());
  SlurmJob job;
  job.name = "lnt-" + sweep.spec.name;
  job.tasks = static_cast<int>(jobs.size());
  job.lnt_binary = self;
  job.out = sweep.out;
  const fs::path script = dir / "sweep.sbatch";
  write_file_atomically(script, slurm_job_script(slurm, job));
  fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);

  // the script's array holds every run; this submission only those not finished (the
  // command line's --array replaces the script's, its throttle included)
  std::string array = array_list(unfinished);
  if (slurm.max_running > 0) array += "%" + std::to_string(slurm.max_running);
  std::vector<std::string> command = {"sbatch", "--parsable", "--array=" + array, script.string()};
  // runs to start again: held until their old folders are gone, which happens only once sbatch took the job
  if (!replaced.empty()) command.insert(command.begin() + 1, "--hold");
  const CommandOutput sbatch = run_command(command);
  if (sbatch.code != 0) {
    std::cerr << "error: sbatch failed (exit " << sbatch.code << "): " << trimmed(sbatch.err) << "\n"
              << "nothing was submitted; the job script is " << script.string() << "\n";
    return 1;
  }
  const std::string id = trimmed(sbatch.out).substr(0, trimmed(sbatch.out).find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    std::cerr << "error: sbatch printed no job id: '" << trimmed(sbatch.out) << "' " << trimmed(sbatch.err) << "\n";
    return 1;
  }
  append_stamped_row(jobs_file(sweep.out), "submitted_utc,job_id,array", id + ",\"" + array + "\"");
  if (!replaced.empty()) {
    for (const fs::path& folder : replaced) {
      { const FolderLock busy(folder, "lnt sweep --overwrite"); }  // refused while a run writes it
      fs::remove_all(folder, ec);
      if (ec) throw UserError("cannot remove '" + folder.string() + "' to start its run again: " + ec.message());
    }
    const CommandOutput release = run_command({"scontrol", "release", id});
    if (release.code != 0) {
      std::cerr << "error: scontrol release " << id << " failed (exit " << release.code << "): " << trimmed(release.err)
                << "\nthe job is held; release it with `scontrol release " << id << "`\n";
      return 1;
    }
  }
  std::cout << "sweep: submitted job " << id << ": " << unfinished.size() << " of " << jobs.size()
            << " runs as array tasks " << array << ", " << slurm.cpus() << " CPUs each\n"
            << "  job script: " << script.string() << "\n"
            << "  watch it:   lnt sweep --status " << sweep.out.string() << "\n"
            << "  the table:  lnt sweep --collect " << sweep.out.string() << " (once the runs are done)\n";
  return 0;
}

std::vector<std::string> slurm_jobs_in_queue(const fs::path& out) {
  const std::vector<std::string> ids = submitted_jobs(out);
  if (ids.empty() || find_on_path("squeue").empty()) return {};
  const CommandOutput q = run_command({"squeue", "-h", "-j", joined(ids, ','), "-o", "%F"});
  // jobs long gone are "invalid" ids: none queued; any other failure must not pass for an empty queue
  if (q.code != 0 && q.err.find("Invalid job id") == std::string::npos)
    throw UserError("squeue failed (exit " + std::to_string(q.code) + "): " + trimmed(q.err) +
                    "; cannot tell whether this sweep's jobs are still queued, so nothing was submitted");
  std::vector<std::string> queued;
  std::stringstream lines(q.out);
  std::string line;
  while (std::getline(lines, line))
    if (!line.empty() && std::find(queued.begin(), queued.end(), line) == queued.end()) queued.push_back(line);
  return queued;
}

std::map<int, QueuedTask> slurm_tasks(const fs::path& out) {
  std::map<int, QueuedTask> tasks;
  const std::vector<std::string> ids = submitted_jobs(out);
  if (ids.empty()) return tasks;
  // ended tasks first, where the cluster keeps accounting; the queue's word is newer
  if (!find_on_path("sacct").empty()) {
    const CommandOutput a = run_command({"sacct", "-n", "-P", "-X", "-j", joined(ids, ','), "-o", "JobID,State"});
    std::stringstream lines(a.code == 0 ? a.out : "");
    std::string line;
    while (std::getline(lines, line)) {
      const auto bar = line.find('|');
      if (bar == std::string::npos) continue;
      const std::string id = line.substr(0, bar);
      const int index = array_index(id);
      if (index >= 0) tasks[index] = {id, line.substr(bar + 1), ""};
    }
  }
  if (!find_on_path("squeue").empty()) {
    const CommandOutput q = run_command({"squeue", "-h", "-r", "-j", joined(ids, ','), "-o", "%i %T %r"});
    std::stringstream lines(q.out);
    std::string line;
    while (std::getline(lines, line)) {
      std::stringstream fields(line);
      QueuedTask task;
      fields >> task.id >> task.state;
      std::getline(fields >> std::ws, task.reason);
      if (task.reason == "None") task.reason.clear();
      const int index = array_index(task.id);
      if (index >= 0) tasks[index] = task;
    }
  }
  return tasks;
}

}  // namespace lnt::cli
