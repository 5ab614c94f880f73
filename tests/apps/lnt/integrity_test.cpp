// Nothing lost, nothing silently wrong, through the lnt binary: a damaged
// checkpoint is refused naming its file and the one before it resumes; a
// second writer of a run folder is refused; a full disk stops a run with its
// last complete checkpoint, which resumes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using namespace testing;  // lnt::testing: running the binary, reading run folders

const std::string kGridworld = "train " LNT_SOURCE_DIR
                               "/configs/gridworld4x4-lnt.toml run.eval_every_steps=300 "
                               "reset.learning_starts=100 forward.learning_starts=100 forward.buffer_size=5000 "
                               "reset.buffer_size=5000 --no-plots --no-progress ";

void flip_byte(const fs::path& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(fs::file_size(file) / 2));
  const char c = static_cast<char>(f.get());
  f.seekp(static_cast<std::streamoff>(fs::file_size(file) / 2));
  f.put(static_cast<char>(c ^ 0x10));
}

nlohmann::json summary_of(const fs::path& run) {
  std::ifstream in(run / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(Integrity, AFlippedByteInAnyCheckpointFileIsRefusedNamingIt) {
  const fs::path dir = temp_dir("flipped");
  ASSERT_EQ(lnt(kGridworld +
                "run.total_steps=700 run.checkpoint_every_steps=300 run.name=base run.output_dir=" + dir.string())
                .code,
            0);
  for (const char* name : {"forward.pt", "reset.pt", "trainer.json"}) {
    const fs::path run = dir / (std::string("flipped_") + name);
    fs::copy(dir / "base", run, fs::copy_options::recursive);
    flip_byte(run / "checkpoints" / name);
    const Output resumed = lnt("train --resume " + run.string() + " run.total_steps=900");
    EXPECT_EQ(resumed.code, 2) << resumed.text;
    EXPECT_NE(resumed.text.find("checkpoint file '" + (run / "checkpoints" / name).string() + "' is damaged"),
              std::string::npos)
        << resumed.text;
    EXPECT_NE(resumed.text.find("--resume-previous continues from it"), std::string::npos) << resumed.text;
    const Output evaluated = lnt("eval " + run.string() + " --episodes 1");  // the manifest covers every file
    EXPECT_EQ(evaluated.code, 2) << evaluated.text;
    EXPECT_EQ(summary_of(run), summary_of(dir / "base"));  // a refused resume writes nothing
  }
  fs::remove_all(dir);
}

// The latest checkpoint damaged: --resume-previous goes on from the one
// before, and the run equals one never stopped.
TEST(Integrity, ADamagedLatestCheckpointFallsBackToThePreviousOne) {
  const fs::path dir = temp_dir("previous");
  const std::string common = kGridworld + "run.checkpoint_every_steps=300 run.output_dir=" + dir.string();
  ASSERT_EQ(lnt(common + " run.name=straight run.total_steps=900").code, 0);
  ASSERT_EQ(lnt(common + " run.name=stopped run.total_steps=700").code, 0);
  const fs::path run = dir / "stopped";
  flip_byte(run / "checkpoints" / "reset.pt");
  const Output resumed = lnt("train --resume " + run.string() + " --resume-previous run.total_steps=900 --no-plots");
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_NE(resumed.text.find("resuming from the previous checkpoint (step 6"), std::string::npos) << resumed.text;
  EXPECT_TRUE(fs::exists(run / "checkpoints.damaged" / "reset.pt"));
  EXPECT_EQ(rows_without_time(run / "progress.csv"), rows_without_time(dir / "straight" / "progress.csv"));
  EXPECT_EQ(summary_of(run)["counters"], summary_of(dir / "straight")["counters"]);
  EXPECT_EQ(lnt("train --resume-previous").code, 2);
  fs::remove_all(dir);
}

// A sweep resuming a run whose latest checkpoint is damaged takes the one before.
TEST(Integrity, ASweepResumesADamagedRunFromItsPreviousCheckpoint) {
  const fs::path dir = temp_dir("sweep_previous");
  const std::string sweep = "sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --seeds 1 --jobs 1 --out " +
                            (dir / "out").string() + " --set run.total_steps=900 --set run.checkpoint_every_steps=300";
  ASSERT_EQ(lnt(sweep).code, 0);
  const fs::path run = dir / "out" / "gridworld4x4-lnt-seed0";
  // make it an interrupted run with a damaged latest checkpoint
  nlohmann::json summary = summary_of(run);
  summary["status"] = "interrupted";
  std::ofstream(run / "summary.json") << summary.dump(2);
  flip_byte(run / "checkpoints" / "trainer.json");
  const Output again = lnt(sweep);
  EXPECT_EQ(again.code, 0) << again.text;
  const std::string text = read_file(dir / "out" / "logs" / "gridworld4x4-lnt-seed0.log");
  EXPECT_NE(text.find("resuming failed (exit 2): resuming from the previous checkpoint"), std::string::npos) << text;
  EXPECT_EQ(text.find("starting the run again"), std::string::npos) << text;
  EXPECT_EQ(summary_of(run)["status"], "completed");
  fs::remove_all(dir);
}

TEST(Integrity, ASecondWriterIsRefusedAndAKilledOneLeavesTheFolderFree) {
  const fs::path dir = temp_dir("writers");
  const std::string first = kGridworld + "run.total_steps=100000000 run.name=long run.output_dir=" + dir.string();
  const fs::path started = dir / "long" / "progress.csv";
  const std::string lnt_binary = LNT_BINARY;
  // the first writer trains on; a second tries the same folder, then the first is killed outright
  const Output out =
      lnt(first + " 2>&1 & pid=$!; for i in $(seq 300); do [ -s " + started.string() +
          " ] && break; sleep 0.1; done; echo first=$pid; " + lnt_binary + " " + first +
          " --overwrite 2>&1; echo second=$?; " + lnt_binary + " train --resume " + (dir / "long").string() +
          " 2>&1; echo resume=$?; echo render:; " + lnt_binary + " render " + (dir / "long").string() + " --out " +
          (dir / "long" / "strip.png").string() + " 2>&1; echo render=$?; kill -KILL $pid; wait $pid; echo killed=$?");
  const size_t at = out.text.find("first=") + 6;
  const std::string pid = out.text.substr(at, out.text.find('\n', at) - at);
  EXPECT_NE(out.text.find("second=2"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("resume=2"), std::string::npos) << out.text;
  // drawing into the folder makes render one of its writers
  const size_t render_at = out.text.find("render:");
  ASSERT_NE(render_at, std::string::npos) << out.text;
  EXPECT_NE(
      out.text.substr(render_at, out.text.find("render=", render_at) - render_at).find("is in use by another process"),
      std::string::npos)
      << out.text;
  EXPECT_NE(out.text.find("render=2"), std::string::npos) << out.text;
  EXPECT_FALSE(fs::exists(dir / "long" / "strip.png"));
  EXPECT_NE(out.text.find("killed=137"), std::string::npos) << out.text;
  EXPECT_NE(
      out.text.find("'" + (dir / "long").string() + "' is in use by another process (process " + pid + ", lnt train: "),
      std::string::npos)
      << out.text;
  const Output after = lnt(kGridworld + "run.total_steps=300 run.name=long --overwrite run.output_dir=" + dir.string());
  EXPECT_EQ(after.code, 0) << after.text;
  fs::remove_all(dir);
}

TEST(Integrity, TwoSweepsCannotShareAnOutFolder) {
  const fs::path dir = temp_dir("two_sweeps");
  const std::string sweep = "sweep " LNT_SOURCE_DIR "/configs/gridworld4x4-lnt.toml --seeds 1 --out " +
                            (dir / "out").string() + " --set run.total_steps=100000000";
  const std::string lnt_binary = LNT_BINARY;
  const Output out = lnt(sweep + " > /dev/null 2>&1 & pid=$!; for i in $(seq 300); do [ -s " +
                         (dir / "out" / "lnt.lock").string() + " ] && break; sleep 0.1; done; " + lnt_binary + " " +
                         sweep + " 2>&1; echo second=$?; kill -TERM $pid; wait $pid");
  EXPECT_NE(out.text.find("second=2"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("is in use by another process"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("lnt sweep: "), std::string::npos) << out.text;
  fs::remove_all(dir);
}

// The disk fills while the run trains (its file size limit drops below a
// checkpoint's size): it stops naming the file, keeps its last complete
// checkpoint and rows, and, with room again, resumes to the run never stopped.
TEST(Integrity, AFullDiskStopsARunWithItsLastCheckpointWhichResumes) {
  const fs::path dir = temp_dir("full_disk");
  const std::string common =
      kGridworld + "run.checkpoint_every_steps=1000 run.total_steps=3000 run.output_dir=" + dir.string();
  ASSERT_EQ(lnt(common + " run.name=straight").code, 0);
  const fs::path run = dir / "full", manifest = run / "checkpoints" / "manifest.json";
  const Output out = lnt(common + " run.name=full 2>&1 & pid=$!; for i in $(seq 3000); do [ -s " + manifest.string() +
                         " ] && break; sleep 0.01; done; prlimit --fsize=200000 --pid $pid; wait $pid; echo exit=$?");
  EXPECT_NE(out.text.find("exit=1"), std::string::npos) << out.text;
  EXPECT_NE(out.text.find("error: cannot write '" + (run / "checkpoints.tmp" / "forward.pt").string() +
                          "': File too large; the checkpoint of step "),
            std::string::npos)
      << out.text;
  EXPECT_FALSE(fs::exists(run / "checkpoints.tmp"));  // the failed save's part is removed
  const nlohmann::json stopped = summary_of(run);
  EXPECT_EQ(stopped["status"], "interrupted");
  EXPECT_LT(stopped["counters"]["env_steps"].get<int64_t>(), 3000);
  const Output resumed = lnt("train --resume " + run.string() + " --no-plots");
  ASSERT_EQ(resumed.code, 0) << resumed.text;
  EXPECT_EQ(rows_without_time(run / "progress.csv"), rows_without_time(dir / "straight" / "progress.csv"));
  EXPECT_EQ(summary_of(run)["counters"], summary_of(dir / "straight")["counters"]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
