#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace dcada::sweep {

/// Where a sweep stands: counts of this invocation (or shard) and the steps behind the ETA.
struct SweepStatus {
  std::size_t total = 0;              ///< runs of the sweep (or shard)
  std::size_t skipped = 0;            ///< finished before this invocation
  std::size_t rerun = 0;              ///< to run again: finished with another config hash
  std::size_t finished = 0;           ///< finished by this invocation
  std::size_t running = 0;            ///< in progress
  std::uint64_t steps_done = 0;       ///< joint steps run by this invocation (finished and running)
  std::uint64_t steps_remaining = 0;  ///< budgets of the runs not finished, less their steps done
  double elapsed_seconds = 0.0;

  std::size_t done() const { return skipped + finished; }
  /// steps per second of this invocation so far (0 before any step)
  double StepsPerSecond() const;
  /// seconds left at the rate so far; negative when unknown (no step run yet)
  double EtaSeconds() const;
};

/// "1h02m", "4m05s", "12s" (whole seconds; "?" for a negative value).
std::string FormatDuration(double seconds);

/// One progress line: "12/300 runs (4 skipped), 2 running, elapsed 1m05s, 29800 steps/s,
/// ETA 25m10s; last: <last>"; "(4 skipped, 3 rerun)" when runs of another config are redone.
std::string FormatStatus(const SweepStatus& status, const std::string& last);

}  // namespace dcada::sweep
