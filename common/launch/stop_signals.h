#pragma once

namespace dcada::launch {

/// While alive, SIGINT and SIGTERM do not kill the process but are recorded, so that a
/// supervisor can stop its children in order; the previous handlers come back afterwards.
/// Each handler fires once (SA_RESETHAND): a second Ctrl-C kills the process at once, and its
/// children with it (their parent-death signal). One instance at a time.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// The first signal received since construction, or 0.
  static int Received();
};

}  // namespace dcada::launch
