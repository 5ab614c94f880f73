// How a planned run is made from what its folder holds.
#include "lnt/sweep/run_job.hpp"

#include <optional>
#include <sstream>

#include "lnt/config/config_loader.hpp"
#include "lnt/core/error.hpp"
#include "lnt/envs/python_envs.hpp"
#include "lnt/run/folders.hpp"
#include "lnt/run/run_folder.hpp"
#include "lnt/run/run_summary.hpp"

namespace lnt {
namespace fs = std::filesystem;

namespace {

// The first line in which two resolved configs differ, for the message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::stringstream x(a), y(b);
  std::string p, q;
  while (true) {
    const bool more_x = static_cast<bool>(std::getline(x, p)), more_y = static_cast<bool>(std::getline(y, q));
    if (!more_x && !more_y) return "";
    if (!more_x || !more_y || p != q)
      return "it has '" + (more_x ? p : "") + "', this sweep '" + (more_y ? q : "") + "'";
  }
}

}  // namespace

RunJob plan_job(PlannedRun run, const fs::path& out, bool overwrite) {
  RunJob job;
  const fs::path folder = out / run.name;
  RunAttempt fresh;
  fresh.config = run.config;
  fresh.overrides = run.overrides;
  RunAttempt again = fresh;
  again.overwrite = true;
  std::error_code ec;
  if (overwrite || !fs::exists(folder, ec)) {
    job.start = RunJob::Start::fresh;
    job.attempts = {overwrite ? again : fresh};
  } else if (!fs::exists(RunFolder(folder).config(), ec)) {
    job.start = RunJob::Start::restart;  // stopped before it wrote anything worth keeping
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
      const ReadingRunFolder record;
      saved = resolved(load_config(RunFolder(folder).config().string()));
    } catch (const ConfigError& e) {
      throw UserError("run folder '" + folder.string() + "' holds a config lnt cannot read (" + e.what() +
                      "); give --overwrite to start its runs again, or another --out");
    }
    if (saved != planned)
      throw UserError("run folder '" + folder.string() +
                      "' holds a run of another config: " + first_difference(saved, planned) +
                      "; give --overwrite to start its runs again, or another --out");
    std::optional<RunSummary> summary;
    if (fs::exists(RunFolder(folder).summary(), ec)) {
      try {
        summary = read_run_summary(folder);
      } catch (const UserError&) {  // unreadable: the run is made again, from its checkpoint if it has one
      }
    }
    if (summary && summary->status != RunStatus::interrupted) {
      job.start = RunJob::Start::finished;
    } else if (RunFolder(folder).has_checkpoint()) {
      job.start = RunJob::Start::resume;
      RunAttempt resume;
      resume.resume = folder.string();
      RunAttempt previous = resume;
      previous.resume_previous = true;
      // a damaged latest checkpoint: the one before it; neither readable: the same seed from scratch
      job.attempts = {resume, previous, again};
    } else {
      job.start = RunJob::Start::restart;
      job.attempts = {again};
    }
  }
  job.run = std::move(run);
  return job;
}

std::vector<RunJob> plan_jobs(const std::vector<PlannedRun>& runs, const fs::path& out, bool overwrite) {
  std::vector<RunJob> jobs;
  for (const PlannedRun& run : runs) jobs.push_back(plan_job(run, out, overwrite));
  return jobs;
}

std::vector<std::string> train_arguments(const RunAttempt& a) {
  std::vector<std::string> argv = {"train"};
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

}  // namespace lnt
