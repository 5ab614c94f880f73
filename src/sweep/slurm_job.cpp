// Slurm submission options, their checks, and the batch script of a sweep.
#include "lnt/sweep/slurm_job.hpp"

#include <regex>
#include <sstream>

#include "lnt/core/error.hpp"

namespace lnt {

namespace {

bool matches(const std::string& text, const char* pattern) { return std::regex_match(text, std::regex(pattern)); }

// A value goes into a #SBATCH line and a shell script: no quotes, spaces or newlines.
bool is_name(const std::string& value) { return value.empty() || matches(value, "[A-Za-z0-9_.,+-]+"); }

// The script's own lines: a second one would contradict what the backend relies on. sbatch
// takes any unique abbreviation of a long option, as getopt does. Empty: none.
std::string owned_option(const std::string& line) {
  static const std::vector<std::string> owned = {"--array",  "--output",    "--error",    "--requeue", "--no-requeue",
                                                 "--signal", "--open-mode", "--job-name", "--chdir",   "--wrap"};
  const std::string name = line.substr(0, line.find('='));
  for (const std::string& own : owned)
    if (own.rfind(name, 0) == 0) return own;
  return "";
}

}  // namespace

void SlurmOptions::fields(FieldVisitor& f) {
  f.string("partition", partition, true, "sbatch --partition; empty: the cluster's default");
  f.require(is_name(partition), "partition", "'" + partition + "': expected letters, digits and _.,+- only");
  f.string("time", time, true,
           "sbatch --time of each run: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS; empty: the "
           "partition's limit");
  f.require(time.empty() || matches(time, "([0-9]+-)?[0-9]+(:[0-9]{1,2}){0,2}"), "time",
            "'" + time + "': expected minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS, e.g. 1-00:00:00");
  f.integer("cpus_per_task", cpus_per_task, {0, 1024}, "sbatch --cpus-per-task; 0: 2, one thread per agent");
  f.string("mem", mem, true, "sbatch --mem of each run: a number with an optional K, M, G or T; empty: the cluster's");
  f.require(mem.empty() || matches(mem, "[0-9]+[KMGT]?"), "mem",
            "'" + mem + "': expected a size such as 4000, 8G or 500M");
  f.string("account", account, true, "sbatch --account to charge; empty: the user's default");
  f.require(is_name(account), "account", "'" + account + "': expected letters, digits and _.,+- only");
  f.integer("max_running", max_running, {0, 100000}, "array tasks at once (--array=...%N); 0: no limit");
  f.string_list("extra", extra, "more #SBATCH lines, each --option or --option=value, e.g. [\"--qos=long\"]");
  for (const std::string& line : extra) {
    f.require(matches(line, "--[A-Za-z][A-Za-z0-9-]*(=[^\\s'\"`$\\\\;&|<>]+)?"), "extra",
              "'" + line + "': expected one sbatch option, --name or --name=value, without spaces or shell characters");
    const std::string own = owned_option(line);
    f.require(own.empty(), "extra", "'" + line + "': lnt sets " + own + " itself");
  }
}

void SlurmOptions::merge(const SlurmOptions& over) {
  for (auto [mine, theirs] : {std::pair{&partition, &over.partition}, std::pair{&time, &over.time},
                              std::pair{&mem, &over.mem}, std::pair{&account, &over.account}})
    if (!theirs->empty()) *mine = *theirs;
  if (over.cpus_per_task) cpus_per_task = over.cpus_per_task;
  if (over.max_running) max_running = over.max_running;
  extra.insert(extra.end(), over.extra.begin(), over.extra.end());
}

void check_slurm_options(SlurmOptions options, const std::string& where) {
  RuleChecker checker(where);
  options.fields(checker);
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
  if (o.max_running > 0) s << "%" << o.max_running;
  s << "\n#SBATCH --cpus-per-task=" << o.cpus() << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.time.empty()) s << "#SBATCH --time=" << o.time << "\n";
  if (!o.mem.empty()) s << "#SBATCH --mem=" << o.mem << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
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
