// Checkpoint generations: the swap that keeps the one before, and manifests
// that catch a flipped, cut or missing byte naming the file.
#include "lnt/run/checkpoint_store.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::read_file;
using testing::temp_dir;

void write(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Stage and commit a generation whose files hold `tag`.
void save_generation(const fs::path& run, const std::string& tag) {
  const fs::path staging = begin_checkpoint(run);
  write(staging / "forward.pt", "forward weights " + tag);
  write(staging / "reset.pt", "reset weights " + tag);
  write(staging / "trainer.json", "{\"trainer\": \"" + tag + "\"}\n");
  commit_checkpoint(run);
}

// The message of the CheckpointError `verify_checkpoint(dir)` throws, or "" if none.
std::string damage(const fs::path& dir) {
  try {
    verify_checkpoint(dir);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointStore, Crc32IsZlibsOfTheWholeFile) {
  const fs::path dir = temp_dir("checkpoint_crc");
  write(dir / "digits", "123456789");  // the standard check value of CRC-32
  EXPECT_EQ(file_crc32(dir / "digits"), 0xCBF43926u);
  write(dir / "empty", "");
  EXPECT_EQ(file_crc32(dir / "empty"), 0u);
  fs::remove_all(dir);
}

TEST(CheckpointStore, EachSaveKeepsTheGenerationBefore) {
  const fs::path run = temp_dir("checkpoint_generations");
  const fs::path latest = checkpoint_dir(run, CheckpointGeneration::latest),
                 previous = checkpoint_dir(run, CheckpointGeneration::previous);
  save_generation(run, "1");
  EXPECT_TRUE(verify_checkpoint(latest));
  EXPECT_FALSE(fs::exists(previous));
  save_generation(run, "2");
  save_generation(run, "3");
  EXPECT_EQ(read_file(latest / "forward.pt"), "forward weights 3");
  EXPECT_EQ(read_file(previous / "forward.pt"), "forward weights 2");
  EXPECT_TRUE(verify_checkpoint(latest));
  EXPECT_TRUE(verify_checkpoint(previous));
  EXPECT_FALSE(fs::exists(run / "checkpoints.tmp"));
  fs::remove_all(run);
}

TEST(CheckpointStore, AKilledSaveLeavesBothGenerationsWhole) {
  const fs::path run = temp_dir("checkpoint_killed_save");
  save_generation(run, "1");
  save_generation(run, "2");
  // a save killed half-way: its staging folder stays behind, unfinished
  write(begin_checkpoint(run) / "forward.pt", "half");
  EXPECT_EQ(read_file(checkpoint_dir(run, CheckpointGeneration::latest) / "forward.pt"), "forward weights 2");
  EXPECT_TRUE(verify_checkpoint(checkpoint_dir(run, CheckpointGeneration::latest)));
  save_generation(run, "3");  // the next save discards it
  EXPECT_EQ(read_file(checkpoint_dir(run, CheckpointGeneration::previous) / "forward.pt"), "forward weights 2");
  abandon_checkpoint(run);
  EXPECT_FALSE(fs::exists(run / "checkpoints.tmp"));
  fs::remove_all(run);
}

TEST(CheckpointStore, AFlippedCutOrMissingByteIsFoundNamingTheFile) {
  for (const char* name : {"forward.pt", "reset.pt", "trainer.json"}) {
    const fs::path run = temp_dir("checkpoint_damage");
    save_generation(run, "1");
    const fs::path dir = checkpoint_dir(run, CheckpointGeneration::latest), file = dir / name;
    std::string bytes = read_file(file);
    bytes[bytes.size() / 2] ^= 0x01;  // one bit
    write(file, bytes);
    EXPECT_NE(damage(dir).find(file.string() + "' is damaged: its CRC-32 is"), std::string::npos) << damage(dir);

    write(file, bytes.substr(0, bytes.size() - 1));
    EXPECT_NE(damage(dir).find(file.string() + "' is damaged: " + std::to_string(bytes.size() - 1) + " bytes where " +
                               std::to_string(bytes.size()) + " were written"),
              std::string::npos)
        << damage(dir);

    fs::remove(file);
    EXPECT_NE(damage(dir).find(file.string() + "' is missing"), std::string::npos) << damage(dir);
    fs::remove_all(run);
  }
}

TEST(CheckpointStore, AManifestMustBeWholeUnlessAnOlderLntWroteTheCheckpoint) {
  const fs::path run = temp_dir("checkpoint_manifest");
  save_generation(run, "1");
  const fs::path dir = checkpoint_dir(run, CheckpointGeneration::latest);
  write(dir / kCheckpointManifest, "{\"format\": 1, \"files\": {\"forward.pt\": ");
  EXPECT_NE(damage(dir).find("is not a manifest lnt wrote"), std::string::npos) << damage(dir);
  fs::remove(dir / kCheckpointManifest);
  EXPECT_FALSE(verify_checkpoint(dir));  // trainer.json, no manifest: written before manifests
  fs::remove(dir / "trainer.json");
  EXPECT_NE(damage(dir).find("is incomplete"), std::string::npos) << damage(dir);
  EXPECT_NE(damage(run / "nothing").find("there is no checkpoint"), std::string::npos);
  fs::remove_all(run);
}

TEST(CheckpointStore, ThePreviousGenerationCanReplaceADamagedLatest) {
  const fs::path run = temp_dir("checkpoint_promote");
  save_generation(run, "1");
  save_generation(run, "2");
  promote_previous_checkpoint(run);
  EXPECT_EQ(read_file(checkpoint_dir(run, CheckpointGeneration::latest) / "forward.pt"), "forward weights 1");
  EXPECT_EQ(read_file(run / "checkpoints.damaged" / "forward.pt"), "forward weights 2");
  EXPECT_FALSE(fs::exists(checkpoint_dir(run, CheckpointGeneration::previous)));
  fs::remove_all(run);
}

}  // namespace
}  // namespace lnt
