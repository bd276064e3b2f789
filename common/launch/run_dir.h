#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/launch/file_lock.h"

namespace dcada::launch {

/// What `dcada run` and `dcada launch` write into a run directory: an earlier run's results
/// make the directory taken unless they are overwritten (docs/DISTRIBUTED.md §The run
/// directory).
inline constexpr std::string_view kRunDirEntries[] = {"summary.json",
                                                      "episodes.jsonl",
                                                      "metadata.json",
                                                      "processes.json",
                                                      "experiment.pbtxt",
                                                      "proc",
                                                      "logs",
                                                      "capture.pcap",
                                                      "wire.json",
                                                      "wire.md",
                                                      "security",
                                                      "journal",
                                                      "restarts.jsonl",
                                                      "capture.json",
                                                      "wire_timeseries.csv",
                                                      "team.json",
                                                      "live"};

/// The lock file of a run directory (a FileLock: the holder's pid).
inline constexpr std::string_view kRunDirLockFile = ".lock";

/// The entries of kRunDirEntries that exist in `dir`, in that order, then its capture-*.pcap
/// and capture-*.json (captures of other interfaces), sorted.
std::vector<std::string> StaleRunEntries(const std::filesystem::path& dir);

/// A run directory claimed for one run: created when missing and locked (DIR/.lock) until
/// destruction or the process's end. Throws std::invalid_argument naming `flag` and the directory
/// when another process holds the lock (and its pid, when known) or when the directory holds an
/// earlier run's results and `overwrite` is false; nothing in the directory is written or
/// removed then. With `overwrite`, every entry of kRunDirEntries is removed once the lock is
/// held. With `resume` the directory must hold a run's journal, which is kept (--resume).
class RunDirClaim {
 public:
  RunDirClaim(const std::filesystem::path& dir, bool overwrite, const std::string& flag = "--out",
              bool resume = false);
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  FileLock lock_;
};

}  // namespace dcada::launch
