// `lnt sweep --backend slurm` on a real one-node Slurm cluster (started by
// scripts/slurm_cluster.sh as a ctest fixture, SLURM_CONF in the
// environment): a sweep of more tasks than CPUs, one task requeued while it
// runs and then killed with SIGKILL and requeued, one stopped by the time
// limit's signal; its collected table equals the local sweep's digit for digit. And
// bad input refused before anything is submitted.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <regex>
#include <thread>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

// Poll `done` every 0.2 s for at most `seconds`.
bool wait_until(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return done();
}

// The controller's state of one array task (PENDING, RUNNING, COMPLETING, FAILED...), or "" when it
// cannot tell. squeue's empty answer meant both "gone from the queue" and "squeue failed"; read as
// "ended" while the task still ran, it would let the requeue below race the task's own end.
std::string task_state(const std::string& task) {
  const Output q = shell("scontrol -o show job " + task);
  std::smatch m;
  if (q.code != 0 || !std::regex_search(q.text, m, std::regex("JobState=([A-Z_]+)"))) return "";
  return m[1];
}

// Whether a task has ended (and may be requeued): the controller says so, not a failed query.
bool ended(const std::string& state) {
  return state == "FAILED" || state == "COMPLETED" || state == "CANCELLED" || state == "TIMEOUT" ||
         state == "NODE_FAIL" || state == "OUT_OF_MEMORY";
}

// After a requeue the task waits two minutes (Slurm's BeginTime): let it start now.
void start_now(const std::string& task) {
  ASSERT_TRUE(wait_until([&] { return task_state(task) == "PENDING"; }, 60)) << task << ": " << task_state(task);
  const Output update = shell("scontrol update JobId=" + task + " StartTime=now");
  EXPECT_EQ(update.code, 0) << update.text;
}

const std::string kConfigs =
    LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml " LNT_SOURCE_DIR "/configs/gridworld4x4-status_quo.toml";
// long enough to act on each run while it goes, with a periodic checkpoint to resume from
// (120,000 steps: about 20 s a run here since the updates were written by hand; at 30,000 a resumed
// run could end before the test's next step reached it)
const std::string kRuns =
    " --seeds 2 --set run.total_steps=120000 --set run.checkpoint_every_steps=8000 --set lnt.parallel_updates=false";

TEST(Slurm, ASweepSurvivesRequeueTimeLimitAndKillAndCollectsTheLocalTable) {
  const fs::path dir = temp_dir("slurm_sweep");
  const fs::path out = dir / "slurm";
  // 4 tasks of 1 CPU on a node of fewer CPUs than tasks: Slurm queues the rest
  const Output submit =
      lnt("sweep " + kConfigs + kRuns + " --backend slurm --slurm-cpus-per-task 1 --out " + out.string());
  ASSERT_EQ(submit.code, 0) << submit.text;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submit.text, m, std::regex("submitted job ([0-9]+)"))) << submit.text;
  const std::string job = m[1];
  const auto task = [&](int i) { return job + "_" + std::to_string(i); };
  const auto checkpointed = [&](const std::string& run) {
    return fs::exists(out / run / "checkpoints" / "trainer.json");
  };

  // --status while it runs: the queue's and the folders' word
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string status = lnt("sweep --status " + out.string()).text;
        return std::regex_search(status, std::regex("gridworld4x4-lnt-seed0 +running .*" + task(0) + " RUNNING")) &&
               std::regex_search(status,
                                 std::regex("gridworld4x4-status_quo-seed1 +pending .*" + task(3) + " PENDING"));
      },
      60))
      << lnt("sweep --status " + out.string()).text;

  // task 0: requeued while it runs (Slurm signals every process of it)
  ASSERT_TRUE(wait_until([&] { return checkpointed("gridworld4x4-lnt-seed0"); }, 120));
  EXPECT_EQ(shell("scontrol requeue " + task(0)).code, 0);
  start_now(task(0));
  // task 2: the time limit's warning, USR1 to the batch shell only: it puts the task back in the queue itself
  ASSERT_TRUE(wait_until([&] { return checkpointed("gridworld4x4-lnt-seed1"); }, 120));
  const Output warned = shell("scancel --batch --signal=USR1 " + task(2));
  EXPECT_EQ(warned.code, 0) << warned.text;
  start_now(task(2));
  // one event at a time: task 2 back at work (or done) before task 0 is killed (in the three full
  // ctest runs that lost task 0, its kill and task 2's restart fell in the same second)
  ASSERT_TRUE(wait_until(
      [&] {
        const std::string state = task_state(task(2));
        return state == "RUNNING" || state == "COMPLETED";
      },
      120))
      << task_state(task(2));
  // task 0 again, resumed: SIGKILL, no checkpoint on the way out; the task fails and is requeued by hand
  const std::string task0 = "'[s]weep --task 0 --out " + out.string() + "'";  // [s]: not this shell itself
  ASSERT_TRUE(
      wait_until([&] { return task_state(task(0)) == "RUNNING" && shell("pgrep -f " + task0).code == 0; }, 120));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const Output killed = shell("pkill -KILL -f " + task0);
  EXPECT_EQ(killed.code, 0) << killed.text;
  // Requeued by hand until its log says it resumed a second time. Slurm has let a requeued task
  // fail at once in busy full ctest runs: "Killing non-startable batch job: Job credential revoked"
  // when the new launch fell in the second its last one was revoked (so a pause first), and once it
  // left the queue without its batch script running again (no line in its log).
  const fs::path log0_path = out / "logs" / "gridworld4x4-lnt-seed0.log";
  const auto resumed_twice = [&] {
    const std::string log = read_file(log0_path);
    const size_t at = log.find("resuming from the last checkpoint");
    return at != std::string::npos && log.find("resuming from the last checkpoint", at + 1) != std::string::npos;
  };
  for (int attempt = 1;; ++attempt) {
    // ended, not ending: a task still COMPLETING cannot be requeued yet
    ASSERT_TRUE(wait_until([&] { return ended(task_state(task(0))); }, 60)) << task_state(task(0));
    std::this_thread::sleep_for(std::chrono::seconds(2));
    ASSERT_TRUE(wait_until([&] { return shell("scontrol requeue " + task(0)).code == 0; }, 30));
    start_now(task(0));
    if (wait_until(resumed_twice, 60)) break;
    ASSERT_LT(attempt, 3) << "task 0 did not run again after " << attempt << " requeues: " << read_file(log0_path);
    std::cerr << "task 0 did not run again after its requeue (state \"" << task_state(task(0))
              << "\"): requeued once more\n";
  }

  ASSERT_TRUE(wait_until(
      [&] {
        const Output status = lnt("sweep --status " + out.string());
        return status.text.find("4 runs: 4 finished") != std::string::npos;
      },
      300))
      << lnt("sweep --status " + out.string()).text << shell("scontrol -o show job " + task(0)).text
      << shell("tail -n 60 \"$(dirname \"$SLURM_CONF\")/log/slurmctld.log\"").text;
  const Output collected = lnt("sweep --collect " + out.string());
  ASSERT_EQ(collected.code, 0) << collected.text;

  // each interruption was resumed from a checkpoint, not started again: task 0 twice
  const std::string log0 = read_file(out / "logs" / "gridworld4x4-lnt-seed0.log");
  const size_t first = log0.find("resuming from the last checkpoint");
  ASSERT_NE(first, std::string::npos) << log0;
  EXPECT_NE(log0.find("resuming from the last checkpoint", first + 1), std::string::npos) << log0;
  EXPECT_NE(read_file(out / "logs" / "gridworld4x4-lnt-seed1.log").find("resuming from the last checkpoint"),
            std::string::npos);
  EXPECT_NE(read_file(out / "logs" / ("slurm-" + task(2) + ".out")).find("back in the queue"), std::string::npos);

  // the same sweep, locally: the same table, CSV and rows digit for digit
  const Output local = lnt("sweep " + kConfigs + kRuns + " --jobs 2 --out " + (dir / "local").string());
  ASSERT_EQ(local.code, 0) << local.text;
  EXPECT_EQ(read_file(out / "table.txt"), read_file(dir / "local" / "table.txt"));
  EXPECT_EQ(read_file(out / "sweep.csv"), read_file(dir / "local" / "sweep.csv"));
  for (const char* run : {"gridworld4x4-lnt-seed0", "gridworld4x4-status_quo-seed0", "gridworld4x4-lnt-seed1",
                          "gridworld4x4-status_quo-seed1"})
    EXPECT_EQ(rows_without_time(out / run / "progress.csv"), rows_without_time(dir / "local" / run / "progress.csv"))
        << run;
  std::cout << "slurm table:\n"
            << read_file(out / "table.txt") << "local table:\n"
            << read_file(dir / "local" / "table.txt");

  // the same command again: every run is finished, nothing is submitted
  const Output again =
      lnt("sweep " + kConfigs + kRuns + " --backend slurm --slurm-cpus-per-task 1 --out " + out.string());
  EXPECT_EQ(again.code, 0) << again.text;
  EXPECT_NE(again.text.find("nothing to submit"), std::string::npos) << again.text;
  // --overwrite that sbatch refuses removes no run: the folders go only once a job is taken
  const Output refused =
      lnt("sweep " + kConfigs + kRuns + " --backend slurm --overwrite --slurm-partition nosuch --out " + out.string());
  EXPECT_EQ(refused.code, 1) << refused.text;
  EXPECT_TRUE(fs::exists(out / "gridworld4x4-lnt-seed0" / "summary.json"));
  fs::remove_all(dir);
}

// A config that names a Python environment by import path (env.python): the Slurm tasks import it, in
// the lnt binary's own Python, as lnt train does.
TEST(Slurm, TasksImportThePythonEnvironmentTheConfigNames) {
  const fs::path dir = temp_dir("slurm_python");
  const fs::path out = dir / "ledge";
  const Output submit = shell("PYTHONPATH=" LNT_SOURCE_DIR "/examples/python " LNT_BINARY " sweep " LNT_SOURCE_DIR
                              "/examples/python/ledge-lnt.toml --seeds 2 --set run.total_steps=300 --backend slurm "
                              "--slurm-cpus-per-task 1 --out " +
                              out.string());
  ASSERT_EQ(submit.code, 0) << submit.text;
  const auto summary = [&](int seed) { return out / ("ledge-lnt-seed" + std::to_string(seed)) / "summary.json"; };
  ASSERT_TRUE(wait_until([&] { return fs::exists(summary(0)) && fs::exists(summary(1)); }, 600))
      << read_file(out / "logs" / "ledge-lnt-seed0.log");
  for (int seed : {0, 1}) {
    const std::string s = read_file(summary(seed));
    EXPECT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
    EXPECT_NE(s.find("\"env\": \"ledge:Ledge\""), std::string::npos) << s;
  }
  fs::remove_all(dir);
}

TEST(Slurm, BadInputIsRefusedBeforeAnythingIsSubmitted) {
  const fs::path dir = temp_dir("slurm_bad");
  const std::string config = LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --seeds 1 --backend slurm";
  const auto refused = [&](const std::string& args, const std::string& message, int code = 2) {
    const Output o = lnt(args);
    EXPECT_EQ(o.code, code) << args << "\n" << o.text;
    EXPECT_NE(o.text.find(message), std::string::npos) << args << "\n" << o.text;
  };
  const std::string out = " --out " + (dir / "out").string();
  refused("sweep " + config + " --out relative/folder", "is relative");
  refused("sweep " + config + " --slurm-qos high" + out, "--slurm-qos");
  refused("sweep " + config + " --slurm-time 2h" + out, "--slurm-time '2h'");
  refused("sweep " + config + " --slurm-extra=--array=0-9" + out, "lnt sets --array itself");
  refused("sweep " + config + " --slurm-extra='--comment=a;b'" + out, "without spaces or shell characters");
  refused("sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --slurm-time 10" + out, "need --backend slurm");
  // no sbatch on the PATH
  const Output no_sbatch = shell("PATH=/nonexistent " LNT_BINARY " sweep " + config + out);
  EXPECT_EQ(no_sbatch.code, 2) << no_sbatch.text;
  EXPECT_NE(no_sbatch.text.find("no sbatch on the PATH"), std::string::npos) << no_sbatch.text;
  EXPECT_FALSE(fs::exists(dir / "out")) << "nothing is written before the checks pass";
  // an unknown option in an experiment file's [slurm]
  const fs::path file = dir / "bad.toml";
  std::ofstream(file) << "[experiment]\nconfigs = [\"" LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml\"]\n"
                      << "[slurm]\nqos = \"high\"\n[tiers.quick]\n";
  refused("sweep " + file.string() + " --backend slurm" + out, "slurm.qos: unknown key");
  // sbatch itself refuses: its stderr is shown, and the job script is kept to read
  refused("sweep " + config + " --slurm-partition nosuch" + out, "sbatch failed", 1);
  refused("sweep " + config + " --slurm-partition nosuch" + out, "partition", 1);
  EXPECT_TRUE(fs::exists(dir / "out" / "slurm" / "sweep.sbatch"));
  EXPECT_FALSE(fs::exists(dir / "out" / "slurm" / "jobs.csv"));
  // --status and --collect of a folder that holds no sweep
  refused("sweep --status " + dir.string(), "holds no sweep");
  refused("sweep --collect " + dir.string(), "holds no sweep");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
