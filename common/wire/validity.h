#pragma once
// Whether a capture can be trusted (docs/WIRE.md §Validity): the kernel dropped no frame,
// every IPv4 fragment found its datagram, and every sample the writers counted is on the wire
// unless the transport explains why not.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/wire/analysis.h"
#include "common/wire/live_capture.h"
#include "common/wire/report.h"

namespace dcada::wire {

/// What the analysis knows about how the capture was made and what the transport does.
struct CaptureContext {
  /// per WireResult::sources entry: its sidecar (capture_<iface>.json), nullopt without one
  std::vector<std::optional<CaptureStats>> stats;
  /// set when the run's transport drops packets on purpose before they are sent (e.g.
  /// Internal/Test/XmitLossiness of the lossy profiles): missing samples are then explained
  std::optional<std::string> loss_reason;
};

/// Reads the sidecar of every source of `r` (ReadCaptureStats).
CaptureContext ReadCaptureContext(const WireResult& r);

struct Validity {
  bool valid = true;
  std::vector<std::string> reasons;   ///< why not valid (each a sentence)
  std::vector<std::string> warnings;  ///< what could not be checked
  /// per topic with samples missing on the wire: topic, missing, explained, reason
  nlohmann::ordered_json missing_samples = nlohmann::ordered_json::array();
};

Validity Validate(const WireResult& r, const RunCounts& counts, const CaptureContext& context);

}  // namespace dcada::wire
