// The folder lock: flock on a file that also says who holds it.
#include "lnt/run/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace lnt {

namespace {

// This process's command line, its arguments separated by spaces.
std::string own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!line.empty() && line.back() == '\0') line.pop_back();
  for (char& c : line)
    if (c == '\0') c = ' ';
  return line;
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& folder, const std::string& purpose) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw UserError("cannot create folder '" + folder.string() + "': " + ec.message());
  path_ = folder / kFileName;
  while (!try_lock(folder)) {
  }
  std::ostringstream who;
  who << "process " << ::getpid() << ", " << purpose << ": " << own_command_line() << "\n";
  const std::string text = who.str();
  // who holds it, for the next one to ask; the lock itself does not depend on it
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, text.data(), text.size(), 0);
  }
}

bool FolderLock::try_lock(const std::filesystem::path& folder) {
  // close-on-exec: a plot script or run started from here does not inherit the lock
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw UserError("cannot open the lock file '" + path_.string() + "': " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::ifstream in(path_);
    std::string holder((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) throw UserError("cannot lock '" + path_.string() + "': " + std::strerror(error));
    throw FolderBusy("'" + folder.string() + "' is in use by another process (" +
                     (holder.empty() ? std::string("it has not said which yet") : holder) +
                     "); wait for it to end, or stop it first");
  }
  // the holder before us removes the file as it lets go: a lock on a file no longer at the path is no lock
  struct stat held {
  }, named{};
  if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
      held.st_dev == named.st_dev)
    return true;
  ::close(fd_);
  fd_ = -1;
  return false;
}

bool FolderLock::is_held(const std::filesystem::path& folder) {
  struct stat st {};
  if (::stat((folder / kFileName).c_str(), &st) != 0) return false;
  // "1: FLOCK  ADVISORY  WRITE 1234 08:01:5678 0 EOF": device (hex major:minor) and inode
  std::ostringstream id;
  id << std::hex << std::setfill('0') << std::setw(2) << major(st.st_dev) << ':' << std::setw(2) << minor(st.st_dev)
     << ':' << std::dec << st.st_ino;
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream fields(line);
    std::string number, kind, mode, access, pid, where;
    fields >> number >> kind;
    if (kind == "->") fields >> kind;  // a process waiting for the lock
    fields >> mode >> access >> pid >> where;
    if (kind == "FLOCK" && where == id.str()) return true;
  }
  return false;
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: a finished run leaves no lock file behind
  ::close(fd_);             // releases the lock
}

}  // namespace lnt
