#include "common/launch/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace dcada::launch {

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

FileLock::FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

FileLock& FileLock::operator=(FileLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

std::optional<FileLock> FileLock::TryAcquire(const std::filesystem::path& file) {
  bool writable = true;
  int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) {
    fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);  // another user's file
    writable = false;
  }
  if (fd < 0) return FileLock();
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return std::nullopt;
  }
  if (writable) {
    const std::string pid = std::to_string(::getpid()) + "\n";
    // best effort: the lock is what matters, the pid only names its holder
    if (::ftruncate(fd, 0) == 0 && ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      (void)::ftruncate(fd, 0);
    }
  }
  return FileLock(fd);
}

bool FileLock::HeldElsewhere(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);  // releases it again when it was taken here
  return held;
}

std::optional<long> FileLock::HolderPid(const std::filesystem::path& file) {
  std::ifstream in(file);
  long pid = 0;
  if (in >> pid && pid > 0) return pid;
  return std::nullopt;
}

}  // namespace dcada::launch
