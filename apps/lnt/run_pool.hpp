// The local backend: a sweep's runs as child processes (`lnt train`), a few
// at a time, on this machine; and one run in this process, as a Slurm array
// task makes it.
#pragma once

#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "lnt/sweep/run_job.hpp"
#include "lnt/sweep/sweep.hpp"

namespace lnt::cli {

// Run the jobs that are not finished as child processes, `parallel` at a
// time; a resume refused for a damaged checkpoint (exit 2) tries the next
// attempt. A stop signal passes one SIGTERM to each running run and starts no
// more; should the sweep itself be killed, its runs get a SIGHUP
// ($LNT_PARENT_PID). Returns each job's exit code (0 for those finished before);
// `started`, if given, receives how many runs it started (a stop leaves the rest).
std::vector<int> run_pool(std::vector<RunJob>& jobs, int parallel, const std::filesystem::path& logs,
                          size_t* started = nullptr);

// Make one job in this process, attempt after attempt while resuming is
// refused for a damaged checkpoint. A process of its own has one stop signal
// to handle: Slurm signals every process of a task at once. Returns the exit code.
int run_in_process(const RunJob& job, const std::filesystem::path& log);

}  // namespace lnt::cli
