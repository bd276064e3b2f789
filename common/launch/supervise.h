#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/launch/supervisor.h"

namespace dcada::launch {

/// When a supervised run ends and how it is stopped.
struct SupervisePolicy {
  std::size_t primary = 0;  ///< the child whose exit with status 0 ends the run (coordinator)
  std::chrono::milliseconds poll_interval = kPollInterval;
  std::chrono::milliseconds stop_grace = kStopGrace;  ///< SIGTERM to SIGKILL
  /// after the primary's success, how long the others have to exit with status 0
  std::chrono::milliseconds drain_timeout{10'000};
  /// after a child's failure, how long the others have to end by themselves before they are
  /// stopped: a node that fails tells the others, and the one whose failure started it may
  /// exit a little after them; every child that fails in this time is named
  std::chrono::milliseconds failure_settle{1000};
  std::optional<std::chrono::milliseconds> timeout;  ///< the whole run; none when empty
  /// polled every interval: a signal number when the run is to be stopped, else 0
  std::function<int()> stop_requested;
  /// a child that fails first and for which this is true ends the run at once, without the
  /// failure settle time (the launcher restarts the run after a death by a signal)
  std::function<bool(const ChildResult&)> end_at_once;
};

/// How a supervised run ended.
struct Outcome {
  enum class Kind {
    kSuccess,      ///< every child exited with status 0
    kChildFailed,  ///< a child exited non-zero or died by a signal; the others were stopped
    kLeftover,     ///< the primary succeeded but others were still running after the drain
    kTimeout,      ///< the overall timeout passed
    kInterrupted,  ///< stop_requested returned a signal
  };
  Kind kind = Kind::kSuccess;
  /// kChildFailed: the children that failed by themselves (first seen first, within the
  /// failure settle time); kLeftover,
  /// kTimeout, kInterrupted: the children that had to be stopped
  std::vector<std::size_t> children;
  int signal = 0;  ///< kInterrupted: the signal that asked to stop
  bool ok() const { return kind == Kind::kSuccess; }
};

/// Polls the started children until the run ends by the policy; on any end but success stops
/// all the others (SIGTERM, grace, SIGKILL). On return no child of `supervisor` is running.
Outcome Supervise(Supervisor* supervisor, const SupervisePolicy& policy);

/// One paragraph for the user: what ended the run, naming each process, its exit status or
/// signal, and the last "error:" line of its log (or its last line).
std::string Explain(const Outcome& outcome, const Supervisor& supervisor,
                    const SupervisePolicy& policy);

/// "success", "child_failed", "leftover", "timeout", "interrupted"
std::string OutcomeName(Outcome::Kind kind);

}  // namespace dcada::launch
