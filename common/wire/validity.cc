#include "common/wire/validity.h"

#include <set>

#include "common/wire/endpoint_qos.h"

namespace dcada::wire {
namespace {

// whether some reader of `topic` is in a participant none of its writers is in: a sample
// whose readers are all in the writing process is delivered locally, never on the wire
bool HasRemoteReader(const WireResult& r, const std::string& topic) {
  std::set<GuidPrefix> writers;
  for (const Endpoint& e : r.endpoints) {
    if (e.writer && e.info.topic == topic) writers.insert(e.info.guid.prefix);
  }
  for (const Endpoint& e : r.endpoints) {
    if (!e.writer && e.info.topic == topic && writers.count(e.info.guid.prefix) == 0) return true;
  }
  return false;
}

}  // namespace

CaptureContext ReadCaptureContext(const WireResult& r) {
  CaptureContext c;
  for (const CaptureSource& s : r.sources) c.stats.push_back(ReadCaptureStats(s.path));
  return c;
}

Validity Validate(const WireResult& r, const RunCounts& counts, const CaptureContext& context) {
  Validity v;
  auto invalid = [&](std::string reason) {
    v.valid = false;
    v.reasons.push_back(std::move(reason));
  };
  for (std::size_t i = 0; i < r.sources.size(); ++i) {
    const CaptureSource& src = r.sources[i];
    const auto& stats = i < context.stats.size() ? context.stats[i] : std::nullopt;
    if (!stats) {
      v.warnings.push_back(src.path +
                           ": no capture statistics beside it (not made by dcada): "
                           "kernel drops unknown");
      continue;
    }
    if (stats->ps_drop > 0) {
      invalid(src.path + ": the kernel dropped " + std::to_string(stats->ps_drop) + " of " +
              std::to_string(stats->ps_recv) + " frames (ps_drop; the capture fell behind)");
    }
    if (stats->ps_ifdrop > 0) {
      invalid(src.path + ": interface " + stats->interface + " dropped " +
              std::to_string(stats->ps_ifdrop) + " frames (ps_ifdrop)");
    }
    if (stats->frames != src.frames) {
      invalid(src.path + ": the capture wrote " + std::to_string(stats->frames) +
              " frames, the file holds " + std::to_string(src.frames));
    }
  }
  if (r.fragments.incomplete_datagrams > 0) {
    invalid(std::to_string(r.fragments.incomplete_datagrams) +
            " IPv4-fragmented datagrams never completed (" +
            std::to_string(r.fragments.incomplete_fragments) + " fragments, " +
            std::to_string(r.fragments.incomplete_bytes) + " bytes missing from the analysis)");
  }
  if (r.fragments.foreign_fragments > 0) {
    v.warnings.push_back(std::to_string(r.fragments.foreign_fragments) +
                         " later IPv4 fragments without their first fragment (another port's "
                         "datagrams: the filter cannot see their port) are not counted");
  }
  for (const auto& [topic, app] : counts.topics) {
    const auto it = r.topics.find(topic);
    const std::uint64_t on_wire = it == r.topics.end() ? 0 : it->second.samples;
    if (app.samples <= on_wire) continue;
    const std::uint64_t missing = app.samples - on_wire;
    std::string reason;
    if (context.loss_reason) {
      reason = *context.loss_reason;
    } else if (it != r.topics.end() && !HasRemoteReader(r, topic)) {
      reason = "no reader outside the writing process: delivered locally";
    }
    v.missing_samples.push_back({{"topic", topic},
                                 {"missing", missing},
                                 {"explained", !reason.empty()},
                                 {"reason", reason.empty() ? "none" : reason}});
    if (reason.empty()) {
      invalid(topic + ": " + std::to_string(missing) + " of " + std::to_string(app.samples) +
              " samples the writers counted are not on the wire, and the transport drops "
              "nothing");
    }
  }
  return v;
}

}  // namespace dcada::wire
