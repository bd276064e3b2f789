#pragma once
// SIGINT and SIGTERM as a DDS guard condition. A signal handler may not take Cyclone's locks, so
// the signals are blocked in every thread and one thread of the hook's own takes them with
// sigwait and triggers the guard conditions attached to it: the node's thread, blocked in its
// waitset, wakes up as for any other event (the waitset trigger of Cyclone's own examples).

#include <dds/dds.h>
#include <signal.h>

#include <atomic>
#include <string>
#include <thread>

namespace dcada::dds {

class StopSignal {
 public:
  /// Blocks SIGINT and SIGTERM in the calling thread and in every thread created after it
  /// (Cyclone's included), and starts the thread that takes them. Construct it first in main,
  /// before any other thread exists. One instance at a time.
  StopSignal();
  /// Stops the hook's thread and restores the calling thread's signal mask.
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  /// The first SIGINT or SIGTERM received while an instance was alive, or 0.
  static int Received();
  /// Triggers `guard` on the next signal, or at once when one has been received already.
  /// Without a StopSignal alive the guard is only triggered by others (tests).
  static void Attach(dds_entity_t guard);
  /// Forgets `guard` (before it is deleted).
  static void Detach(dds_entity_t guard);

 private:
  void Take(sigset_t set);
  sigset_t old_mask_{};
  std::atomic<bool> closing_{false};
  std::thread thread_;
};

/// "SIGINT", "SIGTERM", else "a stop request" (a stop that no signal asked for).
std::string StopSignalName(int signal);

}  // namespace dcada::dds
