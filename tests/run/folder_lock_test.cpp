// One writer per folder: a second is refused, naming the first; a holder
// that is killed leaves the folder free.
#include "lnt/run/folder_lock.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>

#include "support/files.hpp"

namespace lnt {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;

// What FolderLock's constructor throws, or "" when it takes the lock.
std::string lock_refusal(const fs::path& dir) {
  try {
    FolderLock lock(dir, "second");
  } catch (const FolderBusy& e) {
    return e.what();
  }
  return "";
}

TEST(FolderLock, ASecondWriterIsRefusedNamingTheHolder) {
  const fs::path dir = temp_dir("folder_lock_lock");
  {
    FolderLock first(dir, "first writer");
    const std::string refusal = lock_refusal(dir);
    EXPECT_NE(refusal.find("is in use by another process (process " + std::to_string(getpid()) + ", first writer: "),
              std::string::npos)
        << refusal;
  }
  EXPECT_EQ(lock_refusal(dir), "");  // released with its holder
  fs::remove_all(dir);
}

TEST(FolderLock, WhetherItIsHeldIsAskedWithoutTakingIt) {
  const fs::path dir = temp_dir("folder_lock_held");
  EXPECT_FALSE(FolderLock::is_held(dir));  // no lock file yet
  {
    FolderLock lock(dir, "holder");
    EXPECT_TRUE(FolderLock::is_held(dir));
    EXPECT_TRUE(FolderLock::is_held(dir));  // asking twice took nothing
  }
  EXPECT_FALSE(FolderLock::is_held(dir));
  EXPECT_FALSE(fs::exists(dir / FolderLock::kFileName));  // let go, it leaves no lock file behind
  // held by another process
  const pid_t child = fork();
  if (child == 0) {
    FolderLock lock(dir, "child");
    sleep(30);
    _exit(0);
  }
  bool seen = false;
  for (int i = 0; i < 100 && !seen; ++i) {
    seen = FolderLock::is_held(dir);
    if (!seen) usleep(20000);
  }
  EXPECT_TRUE(seen);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_FALSE(FolderLock::is_held(dir));
  fs::remove_all(dir);
}

TEST(FolderLock, AKilledHolderLeavesTheFolderFree) {
  const fs::path dir = temp_dir("folder_lock_killed_holder");
  int ready[2];
  ASSERT_EQ(pipe(ready), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    FolderLock lock(dir, "child");
    [[maybe_unused]] const ssize_t n = ::write(ready[1], "x", 1);
    pause();
    _exit(0);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  EXPECT_NE(lock_refusal(dir).find("process " + std::to_string(child) + ", child"), std::string::npos);
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  EXPECT_EQ(lock_refusal(dir), "");
  close(ready[0]);
  close(ready[1]);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lnt
