#pragma once
// Attribution of captured RTPS traffic to the run's channels and to kinds of bytes
// (docs/WIRE.md): writer and reader GUIDs are mapped to topic names from the SEDP
// announcements in the same capture, topics to channels by their name.

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "common/wire/capture_file.h"

namespace dcada::wire {

enum class Channel : std::uint8_t {
  kObservation,   ///< dcada_world_observation_r*
  kAction,        ///< dcada_world_action_r<i> (dcada_world_action in older captures)
  kRolloutStart,  ///< dcada_world_rollout_start
  kWorldOther,    ///< any other dcada_world_ topic
  kTeam,          ///< dcada_team_*
  kLogger,        ///< dcada_log_*
  kDiscovery,     ///< built-in endpoints (SPDP, SEDP, participant messages)
  kUnmapped,      ///< user endpoints whose topic is not known (or not a dcada topic)
  kNonRtps,       ///< UDP datagrams that are not RTPS (Cyclone's 1-byte wake-ups)
};
inline constexpr std::size_t kChannelCount = 9;

enum class Kind : std::uint8_t {
  kPayload,        ///< serialized payload of user DATA / DATA_FRAG
  kDataHeader,     ///< the rest of user DATA / DATA_FRAG submessages (ids, SN, inline QoS)
  kHeartbeat,      ///< HEARTBEAT, HEARTBEAT_FRAG of user writers
  kAckNack,        ///< ACKNACK, NACK_FRAG of user endpoints
  kGap,            ///< GAP of user writers
  kDiscovery,      ///< every submessage of a built-in endpoint
  kMessageHeader,  ///< the 20-byte RTPS header and INFO_TS/INFO_DST/INFO_SRC/PAD
  kOther,          ///< other submessages, non-RTPS datagrams
};
inline constexpr std::size_t kKindCount = 8;

std::string_view ChannelName(Channel c);
std::string_view KindName(Kind k);
/// The channel of a topic name (kUnmapped for names that are not the run's).
Channel ChannelOfTopic(std::string_view topic);

/// Counts of one (channel, kind) cell.
struct Cell {
  /// datagrams whose primary submessage is in this cell, and their UDP payload bytes: each
  /// datagram counts once, in the cell of its first submessage that is not a message header
  std::uint64_t packets = 0;
  std::uint64_t udp_bytes = 0;
  std::uint64_t rtps_bytes = 0;   ///< submessage bytes (4 + octetsToNextHeader) in this cell
  std::uint64_t submessages = 0;  ///< submessages counted here (DATA: in kDataHeader)
  std::uint64_t data = 0;         ///< DATA/DATA_FRAG submessages with bytes in this cell
};

/// Per topic: what its user writers sent.
struct TopicStats {
  Channel channel = Channel::kUnmapped;
  std::uint64_t data_submessages = 0;      ///< DATA/DATA_FRAG, every copy (one per destination)
  std::uint64_t samples = 0;               ///< distinct (writer GUID, sequence number)
  std::uint64_t payload_bytes = 0;         ///< every copy
  std::uint64_t sample_payload_bytes = 0;  ///< the first DATA of each distinct sample
  std::uint64_t rtps_bytes = 0;  ///< DATA, DATA_FRAG, HEARTBEAT, GAP and ACKNACK of the topic
  std::uint64_t writers = 0;
  std::uint64_t readers = 0;
};

/// One second of capture time (bin i covers [first + i, first + i + 1) s).
struct SeriesBin {
  std::uint64_t packets = 0;     ///< datagrams led (channels only, as Cell::packets)
  std::uint64_t rtps_bytes = 0;  ///< as Cell::rtps_bytes / TopicStats::rtps_bytes
  std::uint64_t samples = 0;     ///< distinct samples first seen in this second
};
using Series = std::vector<SeriesBin>;

/// A user endpoint announced by SEDP.
struct Endpoint {
  EndpointInfo info;
  bool writer = false;
};

struct WireResult {
  std::array<std::array<Cell, kKindCount>, kChannelCount> cells{};
  std::map<std::string, TopicStats> topics;
  std::uint64_t frames = 0;
  std::uint64_t skipped_frames = 0;
  std::uint64_t datagrams = 0;
  std::uint64_t udp_bytes = 0;
  std::uint64_t rtps_datagrams = 0;
  std::uint64_t malformed_datagrams = 0;  ///< RTPS that did not decode (counted as kOther)
  std::uint64_t endpoints_mapped = 0;     ///< user endpoints learnt from SEDP
  std::uint64_t sedp_fragmented = 0;      ///< SEDP samples in DATA_FRAG (not reassembled)
  FragmentStats fragments;                ///< IPv4 reassembly (capture_file.h)
  std::vector<CaptureSource> sources;     ///< the files analysed
  std::vector<Endpoint> endpoints;        ///< by topic, then writers first, then GUID
  std::array<Series, kChannelCount> channel_series;  ///< per second, per channel
  std::map<std::string, Series> topic_series;        ///< per second, per topic
  double first_time_s = 0, last_time_s = 0;

  Cell& at(Channel c, Kind k) {
    return cells[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
  }
  const Cell& at(Channel c, Kind k) const {
    return cells[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
  }
  /// the sum over the kinds of one channel
  Cell ChannelTotal(Channel c) const;
};

/// Attributes every datagram (two passes: SEDP first, then the traffic).
WireResult Analyze(const std::vector<Datagram>& datagrams);
/// ReadCaptureFile then Analyze.
WireResult AnalyzeCaptureFile(const std::filesystem::path& path);
/// ReadCaptureFiles (several interfaces or hosts, merged) then Analyze.
WireResult AnalyzeCaptures(const std::vector<std::filesystem::path>& paths);

}  // namespace dcada::wire
