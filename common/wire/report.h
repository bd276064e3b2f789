#pragma once
// wire.json and wire.md of a run: the attribution of its capture beside the application's own
// counts (summary.json, proc/*.json).

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/wire/analysis.h"

namespace dcada::wire {

/// What the run's processes say they wrote to one topic (proc/<name>.json, summed).
struct AppTopic {
  std::uint64_t samples = 0;
  std::uint64_t serialized_bytes = 0;
  std::uint64_t rexmit_bytes = 0;  ///< Cyclone's writer statistics
  std::uint64_t throttle_count = 0;
  AppTopic& operator+=(const AppTopic& o) {
    samples += o.samples;
    serialized_bytes += o.serialized_bytes;
    rexmit_bytes += o.rexmit_bytes;
    throttle_count += o.throttle_count;
    return *this;
  }
};

/// What the run's result files say, where they are present.
struct RunCounts {
  std::optional<std::uint64_t> scalar_feedback_bytes;    ///< summary.json: 8 bytes per return
  std::optional<std::uint64_t> team_messages;            ///< summary.json
  std::optional<std::uint64_t> rollouts;                 ///< summary.json
  std::optional<std::uint64_t> steps;                    ///< summary.json steps_used
  std::map<std::string, std::uint64_t> samples_written;  ///< proc/<name>.json, per process
  std::map<std::string, AppTopic> topics;                ///< proc/<name>.json, per topic
};

/// Reads RUN_DIR/summary.json and RUN_DIR/proc/*.json; missing files leave fields empty.
/// Throws std::runtime_error naming the file when one is present but not valid JSON.
RunCounts ReadRunCounts(const std::filesystem::path& run_dir);

struct Validity;

/// The whole report as JSON (schema dcada.wire.v1; docs/WIRE.md), with the verdict of
/// Validate.
nlohmann::ordered_json WireJson(const WireResult& result, const RunCounts& counts,
                                const Validity& validity);
/// The same, validated against the sidecars of the result's sources (validity.h).
nlohmann::ordered_json WireJson(const WireResult& result, const RunCounts& counts);
/// The per-second series of every channel and topic (wire.json `timeseries`).
nlohmann::ordered_json TimeseriesJson(const WireResult& result);
/// The same as CSV: second,scope,name,packets,rtps_bytes,samples (scope channel or topic;
/// packets empty for topics).
std::string TimeseriesCsv(const WireResult& result);
/// The same as Markdown tables.
std::string WireMarkdown(const WireResult& result, const RunCounts& counts);

}  // namespace dcada::wire
