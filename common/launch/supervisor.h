#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dcada::launch {

/// One child process to start.
struct ChildSpec {
  std::string name;                ///< e.g. "robot2"; names the child in messages
  std::vector<std::string> argv;   ///< argv[0] is the executable's path (no PATH lookup)
  std::filesystem::path log_path;  ///< stdout and stderr go here (truncated at start)
};

enum class ChildState { kRunning, kExited, kSignaled };

/// What became of a child, with its resource usage from wait4 once it has been reaped.
struct ChildResult {
  std::string name;
  pid_t pid = -1;
  ChildState state = ChildState::kRunning;
  int exit_code = 0;     ///< when kExited
  int term_signal = 0;   ///< when kSignaled
  bool stopped = false;  ///< the supervisor sent it SIGTERM
  bool killed = false;   ///< the supervisor sent it SIGKILL
  double user_cpu_s = 0;
  double system_cpu_s = 0;
  double max_rss_mib = 0;           ///< ru_maxrss
  double wall_s = 0;                ///< from start to reaping
  std::int64_t reaped_unix_ms = 0;  ///< when it was reaped (system clock, ms since the epoch)

  bool running() const { return state == ChildState::kRunning; }
  /// exited by itself with status 0
  bool succeeded() const { return state == ChildState::kExited && exit_code == 0; }
  /// "exited with status 3", "killed by SIGKILL (sent by the launcher)", "running"
  std::string Describe() const;
};

/// The system clock now, in milliseconds since the epoch (for records other tools compare).
std::int64_t UnixMillis();

/// Starts child processes and reaps them, without any policy: each child runs in a process
/// group of its own (so a terminal's Ctrl-C reaches only the supervising process, which then
/// stops the children in order), with stdin from /dev/null, stdout and stderr to its log, and
/// SIGKILL as its parent-death signal (a supervisor that dies takes its children with it).
/// Signals go to the child's whole group, so a child's own descendants go too. The destructor
/// stops whatever still runs: no child outlives a Supervisor.
class Supervisor {
 public:
  Supervisor() = default;
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  /// Starts a child and returns its index. Throws std::runtime_error naming the child when the
  /// log cannot be opened or the program cannot be executed (the reason is also in its log).
  std::size_t Start(const ChildSpec& spec);

  /// Reaps the children that have exited, without blocking; returns their indices.
  std::vector<std::size_t> Poll();

  /// SIGTERM to every running child, up to `grace` for them to exit, then SIGKILL to the rest;
  /// returns when all are reaped. Returns the indices of the children that were running.
  std::vector<std::size_t> StopAll(std::chrono::milliseconds grace,
                                   std::chrono::milliseconds poll_interval);

  std::size_t size() const { return children_.size(); }
  std::size_t running() const;
  const ChildResult& result(std::size_t i) const { return children_[i].result; }
  const ChildSpec& spec(std::size_t i) const { return children_[i].spec; }

 private:
  struct Child {
    ChildSpec spec;
    ChildResult result;
    std::chrono::steady_clock::time_point started;
  };
  // one wait4 on a running child; true when it was reaped
  bool Reap(Child* child, bool block);
  void Signal(Child* child, int signal);

  std::vector<Child> children_;
};

/// "SIGKILL"; "signal N" when the number has no name.
std::string SignalName(int signal);

/// The default stop grace and polling interval of the launcher.
inline constexpr std::chrono::milliseconds kStopGrace{3000};
inline constexpr std::chrono::milliseconds kPollInterval{20};

}  // namespace dcada::launch
