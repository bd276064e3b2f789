#pragma once
// Pure decoders of the RTPS wire format (OMG DDSI-RTPS 2.x) as Cyclone DDS 0.10 sends it: the
// message header, the submessages and the fields of those the wire analysis attributes, and the
// serialized parameter lists of SEDP endpoint announcements. Byte spans in, plain structs out;
// malformed or truncated input is a WireError, never a read out of bounds.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace dcada::wire {

using Bytes = std::span<const std::uint8_t>;

/// Thrown by the decoders on malformed or truncated input.
class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using GuidPrefix = std::array<std::uint8_t, 12>;

/// A GUID: the participant's prefix and the entity id (key bytes and the kind byte last).
struct Guid {
  GuidPrefix prefix{};
  std::uint32_t entity = 0;  ///< big-endian on the wire: key << 8 | kind
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 flags the 0 of the synthesized <=>
  auto operator<=>(const Guid&) const = default;
};

/// Submessage ids used here.
enum SubmessageId : std::uint8_t {
  kPad = 0x01,
  kAckNack = 0x06,
  kHeartbeat = 0x07,
  kGap = 0x08,
  kInfoTs = 0x09,
  kInfoSrc = 0x0c,
  kInfoReplyIp4 = 0x0d,
  kInfoDst = 0x0e,
  kInfoReply = 0x0f,
  kNackFrag = 0x12,
  kHeartbeatFrag = 0x13,
  kData = 0x15,
  kDataFrag = 0x16,
};

/// Built-in entity ids of the discovery writers.
inline constexpr std::uint32_t kSedpPublicationsWriter = 0x000003c2;
inline constexpr std::uint32_t kSedpSubscriptionsWriter = 0x000004c2;

/// The kind byte of an entity id: 0x02/0x03 user writer, 0x04/0x07 user reader, 0xc0 and up
/// built-in.
inline std::uint8_t EntityKind(std::uint32_t entity) {
  return static_cast<std::uint8_t>(entity & 0xffU);
}
inline bool IsBuiltinEntity(std::uint32_t entity) { return (EntityKind(entity) & 0xc0U) == 0xc0U; }

struct Submessage {
  std::uint8_t id = 0;
  std::uint8_t flags = 0;          ///< bit 0: little endian
  std::size_t offset = 0;          ///< of the submessage header within the message
  std::size_t size = 0;            ///< 4 + octetsToNextHeader (or up to the end of the message)
  std::uint32_t reader_id = 0;     ///< DATA, DATA_FRAG, HEARTBEAT, ACKNACK, GAP, NACK_FRAG, HB_FRAG
  std::uint32_t writer_id = 0;     ///< idem
  std::int64_t sequence = 0;       ///< DATA, DATA_FRAG: writerSN
  std::size_t payload_offset = 0;  ///< DATA, DATA_FRAG: serialized payload within the message
  std::size_t payload_size = 0;    ///< 0 when the submessage carries none
  GuidPrefix prefix{};             ///< INFO_SRC, INFO_DST: the guidPrefix
  bool LittleEndian() const { return (flags & 0x01U) != 0; }
};

struct RtpsMessage {
  std::uint8_t version_major = 0, version_minor = 0;
  std::uint16_t vendor = 0;
  GuidPrefix prefix{};  ///< the source participant
  std::vector<Submessage> submessages;
};

inline constexpr std::size_t kRtpsHeaderSize = 20;

/// True when `bytes` starts with the "RTPS" protocol id and is long enough for the header.
bool IsRtps(Bytes bytes);

/// Decodes one RTPS message (a UDP payload). Throws WireError when it is not RTPS or a
/// submessage runs past the end.
RtpsMessage ParseRtpsMessage(Bytes bytes);

/// A DDS Duration_t as RTPS carries it: seconds and 2^-32 fractions; {0x7fffffff, 0xffffffff}
/// is infinite.
struct RtpsDuration {
  std::int32_t sec = 0;
  std::uint32_t fraction = 0;
  bool Infinite() const { return sec == 0x7fffffff && fraction == 0xffffffffU; }
  double Millis() const;
  auto operator<=>(const RtpsDuration&) const = default;
};

/// The QoS parameters of a SEDP announcement; empty where the announcement omits the
/// parameter (Cyclone omits values equal to the spec's defaults: docs/WIRE.md §Endpoints).
struct SedpQos {
  std::optional<std::uint32_t> reliability;  ///< 1 best effort, 2 reliable
  std::optional<RtpsDuration> max_blocking;  ///< with reliability
  std::optional<std::uint32_t> durability;   ///< 0 volatile, 1 transient local, 2, 3
  std::optional<std::uint32_t> history;      ///< 0 keep last, 1 keep all
  std::optional<std::int32_t> history_depth;
  std::optional<RtpsDuration> deadline;
  std::optional<std::uint32_t> liveliness;  ///< 0 automatic, 1 by participant, 2 by topic
  std::optional<RtpsDuration> lease;        ///< with liveliness
  std::optional<RtpsDuration> latency_budget;
  std::optional<std::uint32_t> ownership;  ///< 0 shared, 1 exclusive
};

/// An endpoint announced by SEDP: its GUID, topic and type names, and its QoS.
struct EndpointInfo {
  Guid guid;
  std::string topic;
  std::string type;
  SedpQos qos;
};

/// Decodes the serialized payload of a SEDP DATA (encapsulation PL_CDR_LE or PL_CDR_BE, then a
/// parameter list with PID_ENDPOINT_GUID, PID_TOPIC_NAME, PID_TYPE_NAME and the QoS). nullopt
/// when the GUID or the topic is missing (e.g. a disposal that carries the key only); throws
/// WireError on a truncated list.
std::optional<EndpointInfo> ParseSedpEndpoint(Bytes payload);

}  // namespace dcada::wire
