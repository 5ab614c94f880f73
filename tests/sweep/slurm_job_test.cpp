// The Slurm backend's options and batch script: each option's check, the
// merge of file and flags, and the lines the script must hold for requeue,
// the time limit's signal and the run folders to work.
#include "lnt/sweep/slurm_job.hpp"

#include <gtest/gtest.h>

#include "lnt/core/error.hpp"

namespace lnt {
namespace {

std::string refusal(const SlurmOptions& o) {
  try {
    check_slurm_options(o, "--slurm-");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SlurmJob, EachOptionIsCheckedBeforeItReachesAScript) {
  SlurmOptions o;
  EXPECT_EQ(refusal(o), "");
  for (const char* good : {"90", "30:00", "04:00:00", "1-00", "1-12:00", "2-00:00:00"}) {
    o.time = good;
    EXPECT_EQ(refusal(o), "") << good;
  }
  for (const char* bad : {"2h", "1 day", "1-", "-5"}) {
    o.time = bad;
    EXPECT_NE(refusal(o).find("--slurm-time '" + std::string(bad) + "'"), std::string::npos) << bad;
  }
  o.time.clear();  // empty: the partition's limit
  EXPECT_EQ(refusal(o), "");
  o.mem = "8G";
  EXPECT_EQ(refusal(o), "");
  o.mem = "8 GB";
  EXPECT_NE(refusal(o).find("--slurm-mem"), std::string::npos);
  o.mem.clear();
  o.partition = "gpu;rm -rf";
  EXPECT_NE(refusal(o).find("--slurm-partition"), std::string::npos);
  o.partition = "cpu_long";
  EXPECT_EQ(refusal(o), "");
  o.cpus_per_task = 0;  // 0: the default of 2
  EXPECT_EQ(refusal(o), "");
  o.cpus_per_task = -1;
  EXPECT_NE(refusal(o).find("--slurm-cpus-per-task = -1 is out of range: must be between 0 and 1024"),
            std::string::npos)
      << refusal(o);
  o.cpus_per_task = 4;
  o.extra = {"--qos=long", "--exclusive"};
  EXPECT_EQ(refusal(o), "");
  o.extra = {"--signal=TERM@60"};
  EXPECT_NE(refusal(o).find("lnt sets --signal itself"), std::string::npos);
  o.extra = {"--arr=0-99"};  // sbatch would take the abbreviation
  EXPECT_NE(refusal(o).find("lnt sets --array itself"), std::string::npos);
  o.extra = {"--comment=$(whoami)"};
  EXPECT_NE(refusal(o).find("without spaces or shell characters"), std::string::npos);
  o.extra = {"qos=long"};
  EXPECT_NE(refusal(o).find("--name or --name=value"), std::string::npos);
}

TEST(SlurmJob, TheFlagsOverTheFileAndExtraLinesAdd) {
  SlurmOptions file, flags;
  file.partition = "cpu";
  file.time = "1:00:00";
  file.extra = {"--qos=a"};
  flags.time = "2:00:00";
  flags.cpus_per_task = 1;
  flags.extra = {"--nice=5"};
  file.merge(flags);
  EXPECT_EQ(file.partition, "cpu");
  EXPECT_EQ(file.time, "2:00:00");
  EXPECT_EQ(file.cpus(), 1);
  EXPECT_TRUE(file.mem.empty());
  EXPECT_EQ(file.extra, (std::vector<std::string>{"--qos=a", "--nice=5"}));
  EXPECT_EQ(SlurmOptions{}.cpus(), 2);  // one thread per agent
}

TEST(SlurmJob, TheScriptRequeuesResumesAndWritesBesideTheRuns) {
  SlurmOptions o;
  o.partition = "cpu";
  o.time = "1-00:00:00";
  o.max_running = 8;
  o.extra = {"--qos=long"};
  SlurmJob job{"lnt-grid", 12, "/opt/lnt/bin/lnt", "/shared/runs/grid"};
  const std::string s = slurm_job_script(o, job);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  for (const char* line : {"#SBATCH --job-name=lnt-grid\n", "#SBATCH --array=0-11%8\n", "#SBATCH --cpus-per-task=2\n",
                           "#SBATCH --partition=cpu\n", "#SBATCH --time=1-00:00:00\n", "#SBATCH --qos=long\n",
                           "#SBATCH --requeue\n", "#SBATCH --signal=B:USR1@120\n", "#SBATCH --open-mode=append\n",
                           "#SBATCH --output=/shared/runs/grid/logs/slurm-%A_%a.out\n",
                           "'/opt/lnt/bin/lnt' sweep --task \"$task\" --out '/shared/runs/grid' &\n",
                           "scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${task}\""})
    EXPECT_NE(s.find(line), std::string::npos) << line << "\n" << s;
  EXPECT_EQ(s.find("--mem"), std::string::npos);
  EXPECT_EQ(s.find("--account"), std::string::npos);
  // every #SBATCH line comes before the first command: sbatch stops reading them there
  const size_t first_command = s.find("\nset -u");
  EXPECT_EQ(s.find("#SBATCH", first_command), std::string::npos);
  // only the time limit's USR1 is relayed: Slurm's own TERM reaches lnt already
  EXPECT_NE(s.find("trap 'time_limit=1; kill -TERM $run 2>/dev/null' USR1"), std::string::npos);
  EXPECT_NE(s.find("trap ':' TERM"), std::string::npos);
}

}  // namespace
}  // namespace lnt
