// The checkpoints of a run folder, in two generations: checkpoints/ (the
// latest) and checkpoints.previous/ (the one before). A generation is staged
// in checkpoints.tmp/, given a manifest of its files' sizes and CRC-32s, and
// swapped in whole, so a run killed while saving keeps both generations; a
// flipped or missing byte is found on load, naming the file.
#pragma once

#include <filesystem>
#include <string>

#include "lnt/core/error.hpp"

namespace lnt {

// A checkpoint that is missing, incomplete or damaged; the message names the file.
class CheckpointError : public UserError {
 public:
  using UserError::UserError;
};

enum class CheckpointGeneration { latest, previous };

// checkpoints/ or checkpoints.previous/ of a run folder.
std::filesystem::path checkpoint_dir(const std::filesystem::path& run_folder, CheckpointGeneration generation);

// The manifest file of a checkpoint folder: every file's size and CRC-32.
inline constexpr const char* kCheckpointManifest = "manifest.json";

// An empty staging folder for the next generation (what a killed save left is discarded).
std::filesystem::path begin_checkpoint(const std::filesystem::path& run_folder);
// Flush the staged files to disk, record their checksums, and make them the
// latest generation; the latest becomes the previous one.
void commit_checkpoint(const std::filesystem::path& run_folder);
// Drop the staging folder of a save that failed.
void abandon_checkpoint(const std::filesystem::path& run_folder);

// Check every file of a checkpoint folder against its manifest. Throws
// CheckpointError naming the first file that is missing or damaged. Returns
// false, checking nothing, for a checkpoint an lnt before manifests wrote.
bool verify_checkpoint(const std::filesystem::path& dir);

// After resuming from the previous generation: it becomes the latest, and the
// damaged latest is kept aside as checkpoints.damaged/.
void promote_previous_checkpoint(const std::filesystem::path& run_folder);

// CRC-32 (zlib's, the one of gzip and PNG) of a whole file.
uint32_t file_crc32(const std::filesystem::path& path);

}  // namespace lnt
