// Slurm submission options, their checks, and the batch script of a sweep.
#include "lnt/experiment/slurm_job.hpp"

#include <regex>
#include <sstream>

#include "lnt/core/error.hpp"

namespace lnt {

namespace {

bool matches(const std::string& text, const char* pattern) { return std::regex_match(text, std::regex(pattern)); }

// A value goes into a #SBATCH line and a shell script: no quotes, spaces or newlines.
void check_name(const std::optional<std::string>& value, const std::string& key) {
  if (value && !matches(*value, "[A-Za-z0-9_.,+-]+"))
    throw ConfigError(key + " '" + *value + "': expected letters, digits and _.,+- only");
}

}  // namespace

void SlurmOptions::merge(const SlurmOptions& over) {
  if (over.partition) partition = over.partition;
  if (over.time) time = over.time;
  if (over.cpus_per_task) cpus_per_task = over.cpus_per_task;
  if (over.mem) mem = over.mem;
  if (over.account) account = over.account;
  if (over.max_running) max_running = over.max_running;
  extra.insert(extra.end(), over.extra.begin(), over.extra.end());
}

const std::vector<std::string>& slurm_option_keys() {
  static const std::vector<std::string> keys = {"partition", "time",        "cpus_per_task", "mem",
                                                "account",   "max_running", "extra"};
  return keys;
}

void check_slurm_options(const SlurmOptions& o, const std::string& where) {
  check_name(o.partition, where + "partition");
  check_name(o.account, where + "account");
  if (o.time && !matches(*o.time, "([0-9]+-)?[0-9]+(:[0-9]{1,2}){0,2}"))
    throw ConfigError(where + "time '" + *o.time +
                      "': expected minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. 1-00:00:00");
  if (o.mem && !matches(*o.mem, "[0-9]+[KMGT]?"))
    throw ConfigError(where + "mem '" + *o.mem + "': expected a size such as 4000, 8G or 500M");
  if (o.cpus_per_task && (*o.cpus_per_task < 1 || *o.cpus_per_task > 1024))
    throw ConfigError(where + "cpus_per_task must be between 1 and 1024, not " + std::to_string(*o.cpus_per_task));
  if (o.max_running && (*o.max_running < 1 || *o.max_running > 100000))
    throw ConfigError(where + "max_running must be between 1 and 100000, not " + std::to_string(*o.max_running));
  // the script's own lines: a second one would contradict what the backend relies on
  static const std::vector<std::string> owned = {"--array", "--output", "--error", "--requeue", "--no-requeue",
                                                 "--signal", "--open-mode", "--job-name", "--chdir", "--wrap"};
  for (const std::string& line : o.extra) {
    if (!matches(line, "--[A-Za-z][A-Za-z0-9-]*(=[^\\s'\"`$\\\\;&|<>]+)?"))
      throw ConfigError(where + "extra '" + line + "': expected one sbatch option, --name or --name=value, "
                        "without spaces or shell characters");
    // sbatch takes any unique abbreviation of a long option, as getopt does
    const std::string name = line.substr(0, line.find('='));
    for (const std::string& own : owned)
      if (own.rfind(name, 0) == 0) throw ConfigError(where + "extra '" + line + "': lnt sets " + own + " itself");
  }
}

std::string slurm_job_script(const SlurmOptions& o, const SlurmJob& job) {
  std::ostringstream s;
  const std::string out = job.out.string();
  s << "#!/bin/bash\n"
    << "# Written by `lnt sweep --backend slurm`: one array task per run of the sweep in\n"
    << "# " << out << ". Submit it again with `sbatch " << out << "/slurm/sweep.sbatch`:\n"
    << "# finished runs end at once, interrupted ones resume from their checkpoints.\n"
    << "#SBATCH --job-name=" << job.name << "\n"
    << "#SBATCH --array=0-" << job.tasks - 1;
  if (o.max_running) s << "%" << *o.max_running;
  s << "\n#SBATCH --cpus-per-task=" << o.cpus() << "\n";
  if (o.partition) s << "#SBATCH --partition=" << *o.partition << "\n";
  if (o.time) s << "#SBATCH --time=" << *o.time << "\n";
  if (o.mem) s << "#SBATCH --mem=" << *o.mem << "\n";
  if (o.account) s << "#SBATCH --account=" << *o.account << "\n";
  for (const std::string& line : o.extra) s << "#SBATCH " << line << "\n";
  s << "#SBATCH --requeue\n"
    << "#SBATCH --signal=B:USR1@" << kSlurmWarningSeconds << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << out << "/logs/slurm-%A_%a.out\n"
    << "#SBATCH --chdir=" << out << "\n"
    << "set -u\n"
    << "task=${SLURM_ARRAY_TASK_ID:?submit this script with sbatch}\n"
    << "echo \"lnt: task $task of job ${SLURM_ARRAY_JOB_ID:-?} on $(hostname) at $(date -u +%FT%TZ),"
       " restart ${SLURM_RESTART_COUNT:-0}\"\n"
    << "'" << job.lnt_binary.string() << "' sweep --task \"$task\" --out '" << out << "' &\n"
    << "run=$!\n"
    << "# scancel, requeue and preemption signal every process of the task: lnt stops\n"
    << "# with a checkpoint by itself. USR1 before the time limit comes to this shell only.\n"
    << "time_limit=0\n"
    << "trap 'time_limit=1; kill -TERM $run 2>/dev/null' USR1\n"
    << "trap ':' TERM\n"
    << "rc=0\n"
    << "while :; do\n"
    << "  wait $run\n"
    << "  rc=$?\n"
    << "  kill -0 $run 2>/dev/null || break  # a signal ended the wait, not the run\n"
    << "done\n"
    << "if [ \"$time_limit\" = 1 ] && [ \"$rc\" = 143 ]; then\n"
    << "  echo \"lnt: stopped with a checkpoint before the time limit: back in the queue\"\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${task}\" ||\n"
    << "    echo \"lnt: scontrol requeue failed: the run stays interrupted; submit the sweep again to resume it\"\n"
    << "fi\n"
    << "exit $rc\n";
  return s.str();
}

}  // namespace lnt
