#include "common/core/atomic_file.h"
#include "common/core/journal_paths.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dcada::core {
namespace {

[[noreturn]] void Fail(const std::filesystem::path& path, const std::string& what) {
  throw std::runtime_error(path.string() + ": " + what);
}

std::string Errno() { return std::strerror(errno); }

}  // namespace

void WriteFileAtomic(const std::filesystem::path& path, std::string_view content, unsigned mode) {
  namespace fs = std::filesystem;
  // a hidden temporary beside the target, unique per process and call
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) Fail(path, "cannot create directory " + dir.string() + ": " + ec.message());
  // (built by append: GCC 12 warns falsely on "literal" + std::string, bug 105329)
  std::string name = ".";
  name.append(path.filename().string()).append(".tmp-").append(std::to_string(::getpid()));
  name.append("-").append(std::to_string(counter++));
  const fs::path tmp = dir / name;

  const int fd =
      ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) Fail(path, "cannot write: " + Errno());
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = Errno();
      ::close(fd);
      fs::remove(tmp, ec);
      Fail(path, "cannot write: " + reason);
    }
    done += static_cast<std::size_t>(n);
  }
  // durable before visible: fsync, then rename over the target
  const bool synced = ::fsync(fd) == 0;
  const std::string sync_reason = synced ? "" : Errno();
  if (::close(fd) != 0 || !synced) {
    const std::string reason = synced ? Errno() : sync_reason;
    fs::remove(tmp, ec);
    Fail(path, "cannot write: " + reason);
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    Fail(path, "cannot replace: " + ec.message());
  }
}

std::string ReadFileBytes(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) Fail(path, "cannot read: " + Errno());
  std::string content;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string reason = Errno();
      ::close(fd);
      Fail(path, "cannot read: " + reason);
    }
    if (n == 0) break;
    content.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return content;
}

void WriteRobotCheckpoint(const std::filesystem::path& run_dir, int robot, std::uint32_t checkpoint,
                          std::string_view state) {
  WriteFileAtomic(RobotCheckpointFile(run_dir, robot, checkpoint), state);
  if (checkpoint > 2) {
    std::error_code ec;
    std::filesystem::remove(RobotCheckpointFile(run_dir, robot, checkpoint - 2), ec);
  }
}

}  // namespace dcada::core
