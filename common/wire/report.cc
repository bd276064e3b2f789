#include "common/wire/report.h"

#include "common/wire/endpoint_qos.h"
#include "common/wire/validity.h"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace dcada::wire {
namespace {

using nlohmann::ordered_json;

std::optional<nlohmann::json> ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string().append(": ").append(e.what()));
  }
}

std::optional<std::uint64_t> GetU64(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number_unsigned()) return std::nullopt;
  return j[key].get<std::uint64_t>();
}

ordered_json CellJson(const Cell& c) {
  return {{"packets", c.packets},
          {"udp_bytes", c.udp_bytes},
          {"rtps_bytes", c.rtps_bytes},
          {"submessages", c.submessages},
          {"data", c.data}};
}

std::optional<double> Ratio(std::uint64_t a, std::optional<std::uint64_t> b) {
  if (!b || *b == 0) return std::nullopt;
  return static_cast<double>(a) / static_cast<double>(*b);
}

ordered_json OrNull(std::optional<double> v) { return v ? ordered_json(*v) : ordered_json(); }
ordered_json OrNull(std::optional<std::uint64_t> v) {
  return v ? ordered_json(*v) : ordered_json();
}

std::string Fixed(std::optional<double> v, int digits) {
  if (!v) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << *v;
  return s.str();
}

std::string Or(std::optional<std::uint64_t> v) { return v ? std::to_string(*v) : "-"; }

// the application's counts of every topic of one channel
AppTopic ChannelApp(const RunCounts& counts, Channel ch) {
  AppTopic sum;
  for (const auto& [name, a] : counts.topics) {
    if (ChannelOfTopic(name) != ch) continue;
    sum += a;
  }
  return sum;
}

}  // namespace

RunCounts ReadRunCounts(const std::filesystem::path& run_dir) {
  RunCounts c;
  if (const auto s = ReadJson(run_dir / "summary.json")) {
    c.scalar_feedback_bytes = GetU64(*s, "scalar_feedback_bytes");
    // the team samples the run wrote: the method's messages and the checkpoint markers
    c.team_messages = GetU64(*s, "team_messages");
    if (c.team_messages) *c.team_messages += GetU64(*s, "checkpoints").value_or(0);
    c.rollouts = GetU64(*s, "rollouts");
    c.steps = GetU64(*s, "steps_used");
  }
  const auto proc = run_dir / "proc";
  std::error_code ec;
  if (std::filesystem::is_directory(proc, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(proc)) {
      if (entry.path().extension() != ".json") continue;
      const auto j = ReadJson(entry.path());
      if (!j || !j->contains("counters")) continue;
      const nlohmann::json& counters = (*j)["counters"];
      if (const auto n = GetU64(counters, "samples_written")) {
        c.samples_written[entry.path().stem().string()] = *n;
      }
      if (!counters.contains("topics") || !counters["topics"].is_object()) continue;
      for (const auto& [topic, t] : counters["topics"].items()) {
        AppTopic& a = c.topics[topic];
        a.samples += GetU64(t, "samples").value_or(0);
        a.serialized_bytes += GetU64(t, "serialized_bytes").value_or(0);
        a.rexmit_bytes += GetU64(t, "rexmit_bytes").value_or(0);
        a.throttle_count += GetU64(t, "throttle_count").value_or(0);
      }
    }
  }
  return c;
}

ordered_json WireJson(const WireResult& r, const RunCounts& counts) {
  return WireJson(r, counts, Validate(r, counts, ReadCaptureContext(r)));
}

ordered_json WireJson(const WireResult& r, const RunCounts& counts, const Validity& v) {
  ordered_json j;
  j["schema"] = "dcada.wire.v1";
  j["valid"] = v.valid;
  j["invalid_reasons"] = v.reasons;
  j["warnings"] = v.warnings;
  j["missing_samples"] = v.missing_samples;
  const CaptureContext context = ReadCaptureContext(r);
  ordered_json files = ordered_json::array();
  std::uint64_t ps_recv = 0, ps_drop = 0, ps_ifdrop = 0;
  for (std::size_t i = 0; i < r.sources.size(); ++i) {
    const CaptureSource& s = r.sources[i];
    const auto& stats = context.stats[i];
    files.push_back({{"path", s.path},
                     {"link_type", s.link_type},
                     {"frames", s.frames},
                     {"datagrams", s.datagrams},
                     {"stats", stats ? stats->ToJson() : ordered_json()}});
    if (stats) {
      ps_recv += stats->ps_recv;
      ps_drop += stats->ps_drop;
      ps_ifdrop += stats->ps_ifdrop;
    }
  }
  const FragmentStats& f = r.fragments;
  j["capture"] = {{"files", files},
                  {"ps_recv", ps_recv},
                  {"ps_drop", ps_drop},
                  {"ps_ifdrop", ps_ifdrop},
                  {"ip_fragments", f.fragments},
                  {"reassembled_datagrams", f.reassembled_datagrams},
                  {"reassembled_fragments", f.reassembled_fragments},
                  {"duplicate_fragments", f.duplicate_fragments},
                  {"incomplete_fragmented_datagrams", f.incomplete_datagrams},
                  {"incomplete_fragments", f.incomplete_fragments},
                  {"incomplete_fragment_bytes", f.incomplete_bytes},
                  {"foreign_fragments", f.foreign_fragments},
                  {"foreign_fragment_bytes", f.foreign_bytes},
                  {"frames", r.frames},
                  {"skipped_frames", r.skipped_frames},
                  {"datagrams", r.datagrams},
                  {"udp_bytes", r.udp_bytes},
                  {"rtps_datagrams", r.rtps_datagrams},
                  {"malformed_datagrams", r.malformed_datagrams},
                  {"endpoints_mapped", r.endpoints_mapped},
                  {"sedp_fragmented", r.sedp_fragmented},
                  {"duration_s", r.last_time_s - r.first_time_s}};
  ordered_json channels = ordered_json::object();
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const auto ch = static_cast<Channel>(c);
    ordered_json kinds = ordered_json::object();
    for (std::size_t k = 0; k < kKindCount; ++k) {
      const Cell& cell = r.cells[c][k];
      if (cell.packets == 0 && cell.rtps_bytes == 0 && cell.udp_bytes == 0) continue;
      kinds[std::string(KindName(static_cast<Kind>(k)))] = CellJson(cell);
    }
    ordered_json entry = {{"total", CellJson(r.ChannelTotal(ch))}, {"kinds", kinds}};
    if (!counts.topics.empty() && ch != Channel::kDiscovery && ch != Channel::kNonRtps &&
        ch != Channel::kUnmapped) {
      const AppTopic a = ChannelApp(counts, ch);
      entry["application"] = {{"samples_written", a.samples},
                              {"serialized_bytes", a.serialized_bytes},
                              {"rexmit_bytes", a.rexmit_bytes}};
    }
    if (counts.rollouts && *counts.rollouts > 0) {
      entry["rtps_bytes_per_rollout"] = *Ratio(r.ChannelTotal(ch).rtps_bytes, counts.rollouts);
    }
    channels[std::string(ChannelName(ch))] = entry;
  }
  j["channels"] = channels;
  ordered_json topics = ordered_json::object();
  for (const auto& [name, t] : r.topics) {
    topics[name] = {{"channel", std::string(ChannelName(t.channel))},
                    {"writers", t.writers},
                    {"readers", t.readers},
                    {"data_submessages", t.data_submessages},
                    {"samples", t.samples},
                    {"payload_bytes", t.payload_bytes},
                    {"sample_payload_bytes", t.sample_payload_bytes},
                    {"rtps_bytes", t.rtps_bytes}};
    const auto app = counts.topics.find(name);
    if (app != counts.topics.end()) {
      const AppTopic& a = app->second;
      topics[name]["application"] = {{"samples_written", a.samples},
                                     {"serialized_bytes", a.serialized_bytes},
                                     {"rexmit_bytes", a.rexmit_bytes},
                                     {"throttle_count", a.throttle_count}};
      // wire minus application: 0 when every sample went out once, as serialized
      topics[name]["samples_missing_on_wire"] =
          static_cast<std::int64_t>(a.samples) - static_cast<std::int64_t>(t.samples);
      topics[name]["payload_bytes_difference"] = static_cast<std::int64_t>(t.sample_payload_bytes) -
                                                 static_cast<std::int64_t>(a.serialized_bytes);
    }
  }
  j["topics"] = topics;
  const Cell team = r.ChannelTotal(Channel::kTeam);
  std::uint64_t team_samples = 0;
  for (const auto& [name, t] : r.topics) {
    if (t.channel == Channel::kTeam) team_samples += t.samples;
  }
  j["team"] = {{"rtps_bytes", team.rtps_bytes},
               {"udp_bytes", team.udp_bytes},
               {"scalar_feedback_bytes", OrNull(counts.scalar_feedback_bytes)},
               {"ratio", OrNull(Ratio(team.rtps_bytes, counts.scalar_feedback_bytes))},
               {"samples_on_wire", team_samples},
               {"team_messages", OrNull(counts.team_messages)}};
  ordered_json written = ordered_json::object();
  std::uint64_t total_written = 0;
  for (const auto& [name, n] : counts.samples_written) {
    written[name] = n;
    total_written += n;
  }
  std::uint64_t total_samples = 0;
  for (const auto& [name, t] : r.topics) total_samples += t.samples;
  j["application"] = {{"samples_written", written},
                      {"samples_written_total", total_written},
                      {"samples_on_wire_total", total_samples},
                      {"steps", OrNull(counts.steps)},
                      {"rollouts", OrNull(counts.rollouts)}};
  ordered_json endpoints = ordered_json::array();
  for (const Endpoint& e : r.endpoints) endpoints.push_back(EndpointJson(e));
  j["endpoints"] = endpoints;
  j["timeseries"] = TimeseriesJson(r);
  return j;
}

std::string WireMarkdown(const WireResult& r, const RunCounts& counts) {
  std::ostringstream md;
  md << "# Wire traffic\n\n"
     << r.datagrams << " UDP datagrams, " << r.udp_bytes << " UDP payload bytes ("
     << r.rtps_datagrams << " RTPS, " << r.malformed_datagrams << " malformed), "
     << r.endpoints_mapped << " user endpoints mapped from SEDP, "
     << Fixed(r.last_time_s - r.first_time_s, 2) << " s.\n\n";
  md << "## Per channel\n\n| channel | packets | UDP bytes | RTPS bytes | RTPS bytes/rollout | "
        "DATA |";
  for (std::size_t k = 0; k < kKindCount; ++k) md << ' ' << KindName(static_cast<Kind>(k)) << " |";
  md << "\n| --- | ---: | ---: | ---: | ---: | ---: |";
  for (std::size_t k = 0; k < kKindCount; ++k) md << " ---: |";
  md << '\n';
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const Cell t = r.ChannelTotal(static_cast<Channel>(c));
    if (t.packets == 0 && t.rtps_bytes == 0) continue;
    md << "| " << ChannelName(static_cast<Channel>(c)) << " | " << t.packets << " | " << t.udp_bytes
       << " | " << t.rtps_bytes << " | " << Fixed(Ratio(t.rtps_bytes, counts.rollouts), 1) << " | "
       << t.data << " |";
    for (std::size_t k = 0; k < kKindCount; ++k) md << ' ' << r.cells[c][k].rtps_bytes << " |";
    md << '\n';
  }
  md << "\nKind columns: RTPS bytes of that kind.\n\n## Per topic\n\n"
     << "Wire: what the capture shows. Application: what the writing processes counted "
        "(samples written, their serialized payloads, Cyclone's retransmitted bytes).\n\n"
     << "| topic | channel | writers | readers | DATA | samples | payload bytes | sample payload "
        "bytes | RTPS bytes | app samples | app serialized bytes | rexmit bytes |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& [name, t] : r.topics) {
    const auto app = counts.topics.find(name);
    const bool has_app = app != counts.topics.end();
    md << "| " << name << " | " << ChannelName(t.channel) << " | " << t.writers << " | "
       << t.readers << " | " << t.data_submessages << " | " << t.samples << " | " << t.payload_bytes
       << " | " << t.sample_payload_bytes << " | " << t.rtps_bytes << " | "
       << (has_app ? std::to_string(app->second.samples) : "-") << " | "
       << (has_app ? std::to_string(app->second.serialized_bytes) : "-") << " | "
       << (has_app ? std::to_string(app->second.rexmit_bytes) : "-") << " |\n";
  }
  const auto j = WireJson(r, counts);
  const auto& team = j["team"];
  md << "\n## Team channel vs the scalar proxy\n\n"
     << "| RTPS bytes | UDP bytes | scalar proxy bytes | ratio | samples on wire | team messages "
        "|\n| ---: | ---: | ---: | ---: | ---: | ---: |\n"
     << "| " << team["rtps_bytes"].get<std::uint64_t>() << " | "
     << team["udp_bytes"].get<std::uint64_t>() << " | " << Or(counts.scalar_feedback_bytes) << " | "
     << Fixed(Ratio(team["rtps_bytes"].get<std::uint64_t>(), counts.scalar_feedback_bytes), 1)
     << " | " << team["samples_on_wire"].get<std::uint64_t>() << " | " << Or(counts.team_messages)
     << " |\n";
  if (!counts.samples_written.empty()) {
    md << "\n## Samples written (application) vs on the wire\n\n| process | samples written |\n"
       << "| --- | ---: |\n";
    for (const auto& [name, n] : counts.samples_written) md << "| " << name << " | " << n << " |\n";
    md << "| total | " << j["application"]["samples_written_total"].get<std::uint64_t>()
       << " |\n\nDistinct samples on the wire: "
       << j["application"]["samples_on_wire_total"].get<std::uint64_t>() << ".\n";
  }
  return md.str();
}

}  // namespace dcada::wire
