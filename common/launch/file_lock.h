#pragma once

#include <filesystem>
#include <optional>

namespace dcada::launch {

/// An exclusive advisory lock (flock) on a file, held until destruction (or until the process
/// dies: the kernel drops a flock with its last descriptor, so a crash cannot leave it held).
/// The holder writes its pid into the file, so that another process that finds the lock taken
/// can say who holds it.
class FileLock {
 public:
  FileLock() = default;
  ~FileLock();
  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  /// The lock on `file` (created, mode 0666 less the umask, when missing), its content replaced
  /// by this process's pid; nullopt when another process holds it. When the file can be opened
  /// only for reading (another user's), the lock is taken but no pid written; when it cannot
  /// be opened at all the returned lock holds nothing (held() is false).
  static std::optional<FileLock> TryAcquire(const std::filesystem::path& file);
  /// Whether another process holds the lock on `file` right now (false when there is no file).
  static bool HeldElsewhere(const std::filesystem::path& file);
  /// The pid written into `file` by its holder, if it is there and a number.
  static std::optional<long> HolderPid(const std::filesystem::path& file);
  bool held() const { return fd_ >= 0; }

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace dcada::launch
