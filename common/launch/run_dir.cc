#include "common/launch/run_dir.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace dcada::launch {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void InUse(const fs::path& dir, const std::string& flag) {
  const fs::path file = dir / kRunDirLockFile;
  const std::optional<long> pid = FileLock::HolderPid(file);
  throw std::invalid_argument(flag + " " + dir.string() + ": the run directory is in use by " +
                              (pid ? "process " + std::to_string(*pid) : "another process") +
                              " (it holds " + file.string() +
                              "); wait for that run to end or choose another " + flag);
}

}  // namespace

std::vector<std::string> StaleRunEntries(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const std::string_view name : kRunDirEntries) {
    if (fs::exists(dir / name, ec)) found.emplace_back(name);
  }
  // the captures of other interfaces (dcada launch --capture IFACE): capture-<iface>.pcap/.json
  std::vector<std::string> captures;
  if (fs::is_directory(dir, ec)) {
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      const std::string ext = entry.path().extension().string();
      if (name.rfind("capture-", 0) == 0 && (ext == ".pcap" || ext == ".json")) {
        captures.push_back(name);
      }
    }
  }
  std::sort(captures.begin(), captures.end());
  found.insert(found.end(), captures.begin(), captures.end());
  return found;
}

RunDirClaim::RunDirClaim(const fs::path& dir, bool overwrite, const std::string& flag, bool resume)
    : dir_(dir) {
  const fs::path file = dir / kRunDirLockFile;
  // refusals first, so that a refused run changes nothing
  if (FileLock::HeldElsewhere(file)) InUse(dir, flag);
  if (resume && !fs::is_directory(dir / "journal")) {
    throw std::invalid_argument(flag + " " + dir.string() +
                                ": holds no run journal (journal/), so there is nothing to "
                                "resume; start the run with --out instead");
  }
  const std::vector<std::string> stale = resume ? std::vector<std::string>{} : StaleRunEntries(dir);
  if (!stale.empty() && !overwrite) {
    std::string names;
    for (const std::string& n : stale) {
      names.append(names.empty() ? "" : ", ").append(n);
      if (fs::is_directory(dir / n)) names += "/";
    }
    throw std::invalid_argument(flag + " " + dir.string() +
                                ": holds the results of an earlier run (" + names +
                                "); pass --overwrite to remove them and run again there, or "
                                "choose another " +
                                flag);
  }
  fs::create_directories(dir);
  std::optional<FileLock> lock = FileLock::TryAcquire(file);
  if (!lock) InUse(dir, flag);  // taken since the check above
  if (!lock->held()) {
    throw std::invalid_argument(flag + " " + dir.string() + ": cannot create " + file.string());
  }
  lock_ = std::move(*lock);
  if (overwrite) {
    for (const std::string& n : stale) fs::remove_all(dir / n);
  }
}

}  // namespace dcada::launch
