#include "common/wire/analysis.h"

#include <algorithm>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

#include "common/protocol/topics.h"
#include "common/wire/rtps.h"

namespace dcada::wire {
namespace {

constexpr std::array<std::string_view, kChannelCount> kChannelNames = {
    "observation", "action",    "rollout_start", "world_other", "team",
    "logger",      "discovery", "unmapped",      "non_rtps"};
constexpr std::array<std::string_view, kKindCount> kKindNames = {
    "payload", "data_header", "heartbeat",      "acknack",
    "gap",     "discovery",   "message_header", "other"};

bool StartsWith(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// what the analysis knows about the run's endpoints
struct Endpoints {
  std::map<Guid, std::string> writers;
  std::map<Guid, std::string> readers;
  std::map<Guid, Endpoint> all;
};

Bytes PayloadOf(const std::vector<std::uint8_t>& bytes, const Submessage& s) {
  return Bytes(bytes).subspan(s.payload_offset, s.payload_size);
}

// pass 1: the SEDP publications and subscriptions of the capture
Endpoints LearnEndpoints(const std::vector<Datagram>& datagrams, WireResult* result) {
  Endpoints e;
  for (const Datagram& d : datagrams) {
    if (!IsRtps(d.payload)) continue;
    RtpsMessage m;
    try {
      m = ParseRtpsMessage(d.payload);
    } catch (const WireError&) {
      continue;  // counted in pass 2
    }
    for (const Submessage& s : m.submessages) {
      const bool pub = s.writer_id == kSedpPublicationsWriter;
      const bool sub = s.writer_id == kSedpSubscriptionsWriter;
      if (!pub && !sub) continue;
      if (s.id == kDataFrag) {
        ++result->sedp_fragmented;
        continue;
      }
      if (s.id != kData || s.payload_size == 0) continue;
      std::optional<EndpointInfo> info;
      try {
        info = ParseSedpEndpoint(PayloadOf(d.payload, s));
      } catch (const WireError&) {
        continue;
      }
      if (!info) continue;
      (pub ? e.writers : e.readers).emplace(info->guid, info->topic);
      e.all.emplace(info->guid, Endpoint{*info, pub});
    }
  }
  result->endpoints_mapped = e.writers.size() + e.readers.size();
  return e;
}

// where one submessage's bytes go
struct Attribution {
  Channel channel = Channel::kUnmapped;
  const std::string* topic = nullptr;  // user endpoints with a known topic
  bool header = true;                  // a message header (the datagram's primary channel)
};

class Attributor {
 public:
  Attributor(const Endpoints& endpoints, WireResult* result, double first_time_s)
      : endpoints_(endpoints), result_(result), first_time_s_(first_time_s) {}

  void Add(const Datagram& d) {
    const double since = d.time_s - first_time_s_;
    bin_ = since > 0 ? static_cast<std::size_t>(since) : 0;
    ++result_->datagrams;
    result_->udp_bytes += d.payload.size();
    if (!IsRtps(d.payload)) {
      Cell& c = result_->at(Channel::kNonRtps, Kind::kOther);
      ++c.packets;
      c.udp_bytes += d.payload.size();
      ++ChannelBin(Channel::kNonRtps).packets;
      return;
    }
    RtpsMessage m;
    try {
      m = ParseRtpsMessage(d.payload);
    } catch (const WireError&) {
      ++result_->malformed_datagrams;
      Cell& c = result_->at(Channel::kUnmapped, Kind::kOther);
      ++c.packets;
      c.udp_bytes += d.payload.size();
      c.rtps_bytes += d.payload.size();
      SeriesBin& b = ChannelBin(Channel::kUnmapped);
      ++b.packets;
      b.rtps_bytes += d.payload.size();
      return;
    }
    ++result_->rtps_datagrams;
    AddMessage(d, m);
  }

 private:
  void AddMessage(const Datagram& d, const RtpsMessage& m) {
    GuidPrefix src = m.prefix;
    GuidPrefix dst{};
    // the bytes of each submessage: (channel or header, kind, bytes)
    struct Part {
      bool header;
      Channel channel;
      Kind kind;
      std::uint64_t bytes;
      bool data;
      bool counted;
    };
    std::vector<Part> parts;
    std::optional<std::pair<Channel, Kind>> primary;
    auto add = [&](Channel c, Kind k, std::uint64_t bytes, bool data, bool counted) {
      parts.push_back({false, c, k, bytes, data, counted});
      if (!primary) primary = std::make_pair(c, k);
    };
    for (const Submessage& s : m.submessages) {
      switch (s.id) {
        case kInfoSrc:
          src = s.prefix;
          parts.push_back({true, Channel::kUnmapped, Kind::kMessageHeader, s.size, false, true});
          continue;
        case kInfoDst:
          dst = s.prefix;
          [[fallthrough]];
        case kInfoTs:
        case kPad:
        case kInfoReply:
        case kInfoReplyIp4:
          parts.push_back({true, Channel::kUnmapped, Kind::kMessageHeader, s.size, false, true});
          continue;
        case kData:
        case kDataFrag: {
          if (IsBuiltinEntity(s.writer_id)) {
            add(Channel::kDiscovery, Kind::kDiscovery, s.size, true, true);
            continue;
          }
          const Guid writer{src, s.writer_id};
          const std::string* topic = Find(endpoints_.writers, writer);
          const Channel c = topic ? ChannelOfTopic(*topic) : Channel::kUnmapped;
          if (s.payload_size > 0) add(c, Kind::kPayload, s.payload_size, true, false);
          add(c, Kind::kDataHeader, s.size - s.payload_size, true, true);
          if (topic) {
            TopicStats& t = result_->topics[*topic];
            ++t.data_submessages;
            t.payload_bytes += s.payload_size;
            t.rtps_bytes += s.size;
            SeriesBin& b = TopicBin(*topic);
            b.rtps_bytes += s.size;
            if (samples_.emplace(writer, s.sequence).second) {
              ++t.samples;
              ++b.samples;
              ++ChannelBin(c).samples;
              if (s.id == kData) t.sample_payload_bytes += s.payload_size;
            }
          }
          continue;
        }
        case kHeartbeat:
        case kHeartbeatFrag:
        case kGap: {
          const Kind k = s.id == kGap ? Kind::kGap : Kind::kHeartbeat;
          if (IsBuiltinEntity(s.writer_id)) {
            add(Channel::kDiscovery, Kind::kDiscovery, s.size, false, true);
            continue;
          }
          const std::string* topic = Find(endpoints_.writers, Guid{src, s.writer_id});
          AddUser(topic, k, s.size, add);
          continue;
        }
        case kAckNack:
        case kNackFrag: {
          if (IsBuiltinEntity(s.writer_id) || IsBuiltinEntity(s.reader_id)) {
            add(Channel::kDiscovery, Kind::kDiscovery, s.size, false, true);
            continue;
          }
          // the writer is the destination's, the reader the source's
          const std::string* topic = Find(endpoints_.writers, Guid{dst, s.writer_id});
          if (!topic) topic = Find(endpoints_.readers, Guid{src, s.reader_id});
          AddUser(topic, Kind::kAckNack, s.size, add);
          continue;
        }
        default:
          parts.push_back({true, Channel::kUnmapped, Kind::kOther, s.size, false, true});
          continue;
      }
    }
    const std::pair<Channel, Kind> home =
        primary.value_or(std::make_pair(Channel::kUnmapped, Kind::kMessageHeader));
    Cell& h = result_->at(home.first, Kind::kMessageHeader);
    h.rtps_bytes += kRtpsHeaderSize;
    Cell& p = result_->at(home.first, home.second);
    ++p.packets;
    p.udp_bytes += d.payload.size();
    SeriesBin& hb = ChannelBin(home.first);
    ++hb.packets;
    hb.rtps_bytes += kRtpsHeaderSize;
    for (const Part& part : parts) {
      const Channel channel = part.header ? home.first : part.channel;
      Cell& c = result_->at(channel, part.kind);
      c.rtps_bytes += part.bytes;
      ChannelBin(channel).rtps_bytes += part.bytes;
      if (part.counted) ++c.submessages;
      if (part.data) ++c.data;
    }
  }

  template <typename AddFn>
  void AddUser(const std::string* topic, Kind k, std::uint64_t bytes, AddFn& add) {
    add(topic ? ChannelOfTopic(*topic) : Channel::kUnmapped, k, bytes, false, true);
    if (topic) {
      result_->topics[*topic].rtps_bytes += bytes;
      TopicBin(*topic).rtps_bytes += bytes;
    }
  }

  static SeriesBin& BinOf(Series* s, std::size_t bin) {
    if (s->size() <= bin) s->resize(bin + 1);
    return (*s)[bin];
  }
  SeriesBin& ChannelBin(Channel c) {
    return BinOf(&result_->channel_series[static_cast<std::size_t>(c)], bin_);
  }
  SeriesBin& TopicBin(const std::string& topic) {
    return BinOf(&result_->topic_series[topic], bin_);
  }

  static const std::string* Find(const std::map<Guid, std::string>& m, const Guid& g) {
    const auto it = m.find(g);
    return it == m.end() ? nullptr : &it->second;
  }

  const Endpoints& endpoints_;
  WireResult* result_;
  double first_time_s_;
  std::size_t bin_ = 0;
  std::set<std::pair<Guid, std::int64_t>> samples_;
};

}  // namespace

std::string_view ChannelName(Channel c) { return kChannelNames[static_cast<std::size_t>(c)]; }
std::string_view KindName(Kind k) { return kKindNames[static_cast<std::size_t>(k)]; }

Channel ChannelOfTopic(std::string_view topic) {
  if (StartsWith(topic, protocol::kObservationTopicPrefix)) return Channel::kObservation;
  if (StartsWith(topic, protocol::kActionTopicPrefix) || topic == protocol::kLegacyActionTopic) {
    return Channel::kAction;
  }
  if (topic == protocol::kRolloutStartTopic) return Channel::kRolloutStart;
  if (StartsWith(topic, protocol::kWorldTopicPrefix)) return Channel::kWorldOther;
  if (StartsWith(topic, protocol::kTeamTopicPrefix)) return Channel::kTeam;
  if (StartsWith(topic, protocol::kLoggerTopicPrefix)) return Channel::kLogger;
  return Channel::kUnmapped;
}

Cell WireResult::ChannelTotal(Channel c) const {
  Cell t;
  for (const Cell& x : cells[static_cast<std::size_t>(c)]) {
    t.packets += x.packets;
    t.udp_bytes += x.udp_bytes;
    t.rtps_bytes += x.rtps_bytes;
    t.submessages += x.submessages;
  }
  // a DATA submessage has bytes in two cells: count it once
  t.data = at(c, Kind::kDataHeader).data + at(c, Kind::kDiscovery).data;
  return t;
}

WireResult Analyze(const std::vector<Datagram>& datagrams) {
  WireResult result;
  const Endpoints endpoints = LearnEndpoints(datagrams, &result);
  for (const auto& [guid, topic] : endpoints.writers) {
    TopicStats& t = result.topics[topic];
    t.channel = ChannelOfTopic(topic);
    ++t.writers;
  }
  for (const auto& [guid, topic] : endpoints.readers) {
    TopicStats& t = result.topics[topic];
    t.channel = ChannelOfTopic(topic);
    ++t.readers;
  }
  for (const auto& [guid, e] : endpoints.all) result.endpoints.push_back(e);
  std::stable_sort(result.endpoints.begin(), result.endpoints.end(),
                   [](const Endpoint& a, const Endpoint& b) {
                     return std::tie(a.info.topic, b.writer, a.info.guid) <
                            std::tie(b.info.topic, a.writer, b.info.guid);
                   });
  if (!datagrams.empty()) {
    result.first_time_s = datagrams.front().time_s;
    result.last_time_s = datagrams.back().time_s;
  }
  // every channel and topic has a bin for every second of the capture, empty or not
  const std::size_t seconds =
      datagrams.empty() ? 0
                        : static_cast<std::size_t>(result.last_time_s - result.first_time_s) + 1;
  for (Series& s : result.channel_series) s.resize(seconds);
  for (const auto& [name, t] : result.topics) result.topic_series[name].resize(seconds);
  Attributor attributor(endpoints, &result, result.first_time_s);
  for (const Datagram& d : datagrams) attributor.Add(d);
  return result;
}

WireResult AnalyzeCaptures(const std::vector<std::filesystem::path>& paths) {
  const CaptureFile file = ReadCaptureFiles(paths);
  WireResult result = Analyze(file.datagrams);
  result.frames = file.frames;
  result.skipped_frames = file.skipped_frames;
  result.fragments = file.fragments;
  result.sources = file.sources;
  return result;
}

WireResult AnalyzeCaptureFile(const std::filesystem::path& path) { return AnalyzeCaptures({path}); }

}  // namespace dcada::wire
