// Checkpoint generations, their manifests and the swap that makes one the latest.
#include "lnt/run/checkpoint_store.hpp"
#include "lnt/run/folders.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

namespace lnt {

namespace fs = std::filesystem;

namespace {

fs::path staging_dir(const fs::path& run_folder) { return RunFolder(run_folder).staging_checkpoints(); }

std::string hex(uint32_t v) {
  std::ostringstream o;
  o << std::hex;
  o.width(8);
  o.fill('0');
  o << v;
  return o.str();
}

// Flush a file or folder to the disk, so that a crash after the swap finds whole files.
void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError("cannot open '" + path.string() + "': " + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  if (rc != 0 && error != EINVAL) throw IoError("cannot write '" + path.string() + "': " + std::strerror(error));
}

void rename_or_throw(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0)
    throw IoError("cannot rename '" + from.string() + "' to '" + to.string() + "': " + std::strerror(errno));
}

}  // namespace

fs::path checkpoint_dir(const fs::path& run_folder, CheckpointGeneration generation) {
  const RunFolder run(run_folder);
  return generation == CheckpointGeneration::latest ? run.checkpoints() : run.previous_checkpoints();
}

uint32_t file_crc32(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError("cannot read '" + path.string() + "'");
  std::vector<char> buffer(1 << 20);
  uLong crc = crc32(0L, Z_NULL, 0);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const std::streamsize n = in.gcount();
    if (n > 0) crc = crc32_z(crc, reinterpret_cast<const Bytef*>(buffer.data()), static_cast<z_size_t>(n));
  }
  if (in.bad()) throw CheckpointError("cannot read '" + path.string() + "'");
  return static_cast<uint32_t>(crc);
}

fs::path begin_checkpoint(const fs::path& run_folder) {
  const fs::path staging = staging_dir(run_folder);
  std::error_code ec;
  fs::remove_all(staging, ec);
  fs::create_directories(staging, ec);
  if (ec) throw IoError("cannot create '" + staging.string() + "': " + ec.message());
  return staging;
}

void abandon_checkpoint(const fs::path& run_folder) {
  std::error_code ec;
  fs::remove_all(staging_dir(run_folder), ec);
}

void commit_checkpoint(const fs::path& run_folder) {
  const fs::path staging = staging_dir(run_folder), latest = checkpoint_dir(run_folder, CheckpointGeneration::latest),
                 previous = checkpoint_dir(run_folder, CheckpointGeneration::previous);
  nlohmann::json files = nlohmann::json::object();
  for (const auto& entry : fs::directory_iterator(staging)) {
    if (!entry.is_regular_file() || entry.path().filename() == kCheckpointManifest) continue;
    sync_path(entry.path());
    files[entry.path().filename().string()] = {{"bytes", fs::file_size(entry.path())},
                                               {"crc32", hex(file_crc32(entry.path()))}};
  }
  const fs::path manifest = staging / kCheckpointManifest;
  {
    std::ofstream out(manifest, std::ios::binary | std::ios::trunc);
    out << nlohmann::json{{"format", 1}, {"files", files}}.dump(1) << "\n";
    if (!out.flush()) throw IoError("cannot write '" + manifest.string() + "': " + std::strerror(errno));
  }
  sync_path(manifest);
  sync_path(staging);

  std::error_code ec;
  if (!fs::exists(latest, ec)) {
    rename_or_throw(staging, latest);
  } else if (::renameat2(AT_FDCWD, staging.c_str(), AT_FDCWD, latest.c_str(), RENAME_EXCHANGE) == 0) {
    // one atomic swap: the new generation is the latest, the old one is in staging
    fs::remove_all(previous, ec);
    rename_or_throw(staging, previous);
  } else {
    // a file system without the swap: for a moment there is no latest, only the previous
    fs::remove_all(previous, ec);
    rename_or_throw(latest, previous);
    rename_or_throw(staging, latest);
  }
  sync_path(run_folder);
}

bool verify_checkpoint(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw CheckpointError("there is no checkpoint '" + dir.string() + "'");
  const fs::path manifest_path = dir / kCheckpointManifest;
  if (!fs::exists(manifest_path, ec)) {
    if (fs::exists(RunFolder::trainer_state(dir), ec)) return false;  // written before manifests existed
    throw CheckpointError("checkpoint '" + dir.string() + "' is incomplete: it has no " + kCheckpointManifest);
  }
  std::ifstream in(manifest_path);
  const nlohmann::json manifest = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (manifest.is_discarded() || !manifest.contains("files") || !manifest["files"].is_object() ||
      manifest["files"].empty())
    throw CheckpointError("'" + manifest_path.string() + "' is damaged: it is not a manifest lnt wrote");
  for (const auto& [name, entry] : manifest["files"].items()) {
    const fs::path file = dir / name;
    if (!entry.is_object() || !entry.contains("bytes") || !entry.contains("crc32"))
      throw CheckpointError("'" + manifest_path.string() + "' is damaged: its entry for " + name + " is malformed");
    if (!fs::exists(file, ec)) throw CheckpointError("checkpoint file '" + file.string() + "' is missing");
    const auto bytes = entry["bytes"].get<uintmax_t>(), found_bytes = fs::file_size(file, ec);
    if (found_bytes != bytes)
      throw CheckpointError("checkpoint file '" + file.string() + "' is damaged: " + std::to_string(found_bytes) +
                            " bytes where " + std::to_string(bytes) + " were written");
    const std::string crc = hex(file_crc32(file));
    if (crc != entry["crc32"].get<std::string>())
      throw CheckpointError("checkpoint file '" + file.string() + "' is damaged: its CRC-32 is " + crc +
                            ", the one written was " + entry["crc32"].get<std::string>());
  }
  return true;
}

void promote_previous_checkpoint(const fs::path& run_folder) {
  const fs::path latest = checkpoint_dir(run_folder, CheckpointGeneration::latest),
                 previous = checkpoint_dir(run_folder, CheckpointGeneration::previous),
                 damaged = RunFolder(run_folder).damaged_checkpoints();
  std::error_code ec;
  fs::remove_all(damaged, ec);
  if (fs::exists(latest, ec)) rename_or_throw(latest, damaged);
  rename_or_throw(previous, latest);
}

}  // namespace lnt
