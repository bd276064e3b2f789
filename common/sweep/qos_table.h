#pragma once
// One row per run of `dcada qos-sweep`, read from the run's own files (summary.json,
// proc/*.json, wire.json, processes.json), and the tables made of them (docs/WIRE.md).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "common/sweep/report.h"

namespace dcada::sweep {

/// Bytes per channel group: the world (observations, actions, rollout starts), the team, the
/// logger (reports, process status, control) and discovery.
struct ChannelBytes {
  std::uint64_t world = 0, team = 0, logger = 0, discovery = 0, total = 0;
};

struct QosRow {
  // what was run (filled by the caller from the variant and the resolved experiment)
  std::string variant, description;
  std::string transport, world_qos;
  double action_timeout_ms = 0;
  // what the run's files say
  bool ok = false;
  std::string error;     ///< why the run did not finish (processes.json), when !ok
  std::string security;  ///< the launch's DDS Security mode (processes.json)
  double setup_s = 0;    ///< the launch's wall time less the run's: start-up and shutdown
  std::uint64_t steps = 0;
  double wall_s = 0, steps_per_s = 0;
  double rtt_p50_us = 0, rtt_p99_us = 0, rtt_max_us = 0;  ///< the simulator's step round trip
  std::uint64_t fallback_actions = 0, late_actions = 0;
  std::optional<ChannelBytes> wire;  ///< RTPS bytes on the wire (wire.json); none: no capture
  ChannelBytes rexmit;               ///< Cyclone's writer statistics, summed over processes
  std::optional<double> reward, success, progress;
};

/// Reads the results of a run (everything but the first group of fields); a missing
/// summary.json makes a row with ok = false and the launcher's message as the error.
QosRow ReadQosRow(const std::filesystem::path& run_dir);

/// The long table (one row per variant), for CSV and JSON Lines, and a narrower one for
/// Markdown.
Table QosTable(const std::vector<QosRow>& rows);
Table QosMarkdownTable(const std::vector<QosRow>& rows);
/// qos_sweep.jsonl: one object per row
std::string QosJsonLines(const std::vector<QosRow>& rows);

}  // namespace dcada::sweep
