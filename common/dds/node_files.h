#pragma once
// internal: what a node writes into its run directory: RUN/proc/<name>.json at exit (NodeMain)
// and RUN/live/<name>.json about once a second during the run (NodeBase; dcada top). The live
// files are a directory of their own: the readers of proc/ (dcada wire, qos-sweep) sum its files

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/config/transport.h"
#include "common/dds/node.h"

namespace dcada::dds::internal {

/// The counters of proc/<name>.json: the scalars, per topic written (samples, serialized bytes,
/// retransmits) and, per topic read or written, its QoS and QoS events ("qos").
nlohmann::ordered_json CountersJson(const NodeCounters& c, const config::TransportParams& t);

/// One topic's QoS events as JSON (proc files, summary.json).
nlohmann::ordered_json QosEventsJson(const config::QosEvents& e);

/// What RUN/live/<name>.json holds; written atomically.
struct LiveFile {
  std::string name;  ///< the process's file name
  std::string role;
  std::string state;  ///< starting, running, ended
  std::int64_t started_unix_ms = 0;
  std::int64_t unix_ms = 0;
  const NodeCounters* counters = nullptr;
  const LiveProgress* progress = nullptr;  ///< the coordinator's; null for the others
};
void WriteLiveFile(const std::filesystem::path& run_dir, const LiveFile& live);

/// Milliseconds since the epoch (system clock).
std::int64_t UnixMillisNow();

}  // namespace dcada::dds::internal
