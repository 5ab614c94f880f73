// One writer per folder: an exclusive flock(2) on FOLDER/lnt.lock, held for
// the lock's lifetime. The kernel releases it when its holder dies, however
// it dies, so a killed run never leaves its folder locked. `lnt train`,
// `--resume` and `render` lock the run folder they write into, `lnt sweep` its
// out folder.
#pragma once

#include <filesystem>
#include <string>

#include "lnt/core/error.hpp"

namespace lnt {

// Another process holds the folder; the message names it.
class FolderBusy : public UserError {
 public:
  using UserError::UserError;
};

class FolderLock {
 public:
  // Lock `folder` (created if missing) for `purpose` ("lnt train", ...).
  // Throws FolderBusy naming the process that holds it, without waiting.
  FolderLock(const std::filesystem::path& folder, const std::string& purpose);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Whether a process holds `folder`'s lock now, asked without taking it (from
  // /proc/locks: a run starting at this moment is not refused for it). A
  // lock held on another machine of a network filesystem is not seen.
  static bool is_held(const std::filesystem::path& folder);

  // The lock file's name inside the folder.
  static constexpr const char* kFileName = "lnt.lock";

 private:
  // Open and lock the file; false when it was removed in between (take it again); throws FolderBusy.
  bool try_lock(const std::filesystem::path& folder);

  int fd_ = -1;
  std::filesystem::path path_;  // The lock file, removed as the lock is let go.
};

}  // namespace lnt
