#include "common/wire/rtps.h"

#include <algorithm>
#include <cstring>

namespace dcada::wire {
namespace {

constexpr std::uint8_t kFlagInlineQos = 0x02;
constexpr std::uint8_t kFlagData = 0x04;  // DATA
constexpr std::uint8_t kFlagKey = 0x08;   // DATA
constexpr std::uint16_t kPidSentinel = 0x0001;
constexpr std::uint16_t kPidTopicName = 0x0005;
constexpr std::uint16_t kPidTypeName = 0x0007;
constexpr std::uint16_t kPidReliability = 0x001a;
constexpr std::uint16_t kPidLiveliness = 0x001b;
constexpr std::uint16_t kPidDurability = 0x001d;
constexpr std::uint16_t kPidOwnership = 0x001f;
constexpr std::uint16_t kPidDeadline = 0x0023;
constexpr std::uint16_t kPidLatencyBudget = 0x0027;
constexpr std::uint16_t kPidHistory = 0x0040;
constexpr std::uint16_t kPidEndpointGuid = 0x005a;
constexpr std::uint16_t kPidVendorSpecific = 0x8000;

// bounds-checked reads of the fields of one message
class Reader {
 public:
  explicit Reader(Bytes bytes) : bytes_(bytes) {}
  void Need(std::size_t offset, std::size_t n, const char* what) const {
    if (offset > bytes_.size() || n > bytes_.size() - offset) {
      throw WireError(std::string("truncated ").append(what));
    }
  }
  std::uint16_t U16(std::size_t offset, bool little, const char* what) const {
    Need(offset, 2, what);
    const auto a = bytes_[offset], b = bytes_[offset + 1];
    return static_cast<std::uint16_t>(little ? (b << 8) | a : (a << 8) | b);
  }
  std::uint32_t U32(std::size_t offset, bool little, const char* what) const {
    Need(offset, 4, what);
    std::uint32_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t k = little ? 3 - i : i;
      v = (v << 8) | bytes_[offset + k];
    }
    return v;
  }
  /// entity ids are octet arrays: always big-endian
  std::uint32_t Entity(std::size_t offset, const char* what) const {
    return U32(offset, /*little=*/false, what);
  }
  GuidPrefix Prefix(std::size_t offset, const char* what) const {
    Need(offset, 12, what);
    GuidPrefix p{};
    std::copy_n(bytes_.begin() + static_cast<std::ptrdiff_t>(offset), 12, p.begin());
    return p;
  }
  std::size_t size() const { return bytes_.size(); }

 private:
  Bytes bytes_;
};

// skips a parameter list starting at `offset`, returns the offset after its sentinel
std::size_t SkipParameterList(const Reader& r, std::size_t offset, std::size_t end, bool little) {
  while (true) {
    if (offset + 4 > end) throw WireError("truncated inline QoS");
    const std::uint16_t pid = r.U16(offset, little, "inline QoS");
    const std::uint16_t len = r.U16(offset + 2, little, "inline QoS");
    offset += 4;
    if (pid == kPidSentinel) return offset;
    if (len > end - offset) throw WireError("truncated inline QoS parameter");
    offset += len;
  }
}

void DecodeData(const Reader& r, Submessage* s) {
  const bool little = s->LittleEndian();
  const std::size_t body = s->offset + 4, end = s->offset + s->size;
  const bool frag = s->id == kDataFrag;
  const std::size_t fixed = frag ? 32 : 20;
  if (s->size < 4 + fixed) throw WireError("truncated DATA submessage");
  const std::uint16_t to_qos = r.U16(body + 2, little, "DATA");
  s->reader_id = r.Entity(body + 4, "DATA readerId");
  s->writer_id = r.Entity(body + 8, "DATA writerId");
  const auto high = static_cast<std::int32_t>(r.U32(body + 12, little, "DATA writerSN"));
  const std::uint32_t low = r.U32(body + 16, little, "DATA writerSN");
  s->sequence = static_cast<std::int64_t>(high) * (std::int64_t{1} << 32) + low;
  std::size_t start = body + 4 + to_qos;
  if (start > end) throw WireError("DATA octetsToInlineQos past the end");
  if ((s->flags & kFlagInlineQos) != 0) start = SkipParameterList(r, start, end, little);
  const bool has_payload = frag || (s->flags & (kFlagData | kFlagKey)) != 0;
  if (has_payload) {
    s->payload_offset = start;
    s->payload_size = end - start;
  }
}

}  // namespace

bool IsRtps(Bytes bytes) {
  return bytes.size() >= kRtpsHeaderSize && std::memcmp(bytes.data(), "RTPS", 4) == 0;
}

RtpsMessage ParseRtpsMessage(Bytes bytes) {
  if (!IsRtps(bytes)) throw WireError("not an RTPS message");
  const Reader r(bytes);
  RtpsMessage m;
  m.version_major = bytes[4];
  m.version_minor = bytes[5];
  m.vendor = r.U16(6, /*little=*/false, "header");
  m.prefix = r.Prefix(8, "header");
  std::size_t offset = kRtpsHeaderSize;
  while (offset < bytes.size()) {
    if (bytes.size() - offset < 4) throw WireError("truncated submessage header");
    Submessage s;
    s.id = bytes[offset];
    s.flags = bytes[offset + 1];
    s.offset = offset;
    const std::uint16_t octets = r.U16(offset + 2, s.LittleEndian(), "submessage header");
    if (octets == 0 && s.id != kPad && s.id != kInfoTs) {
      s.size = bytes.size() - offset;  // the last submessage: up to the end of the message
    } else {
      s.size = 4 + std::size_t{octets};
      if (s.size > bytes.size() - offset) throw WireError("submessage runs past the message");
    }
    switch (s.id) {
      case kData:
      case kDataFrag:
        DecodeData(r, &s);
        break;
      case kAckNack:
      case kHeartbeat:
      case kGap:
      case kNackFrag:
      case kHeartbeatFrag:
        if (s.size < 12) throw WireError("truncated submessage");
        s.reader_id = r.Entity(offset + 4, "readerId");
        s.writer_id = r.Entity(offset + 8, "writerId");
        break;
      case kInfoSrc:
        if (s.size < 24) throw WireError("truncated INFO_SRC");
        s.prefix = r.Prefix(offset + 12, "INFO_SRC");
        break;
      case kInfoDst:
        if (s.size < 16) throw WireError("truncated INFO_DST");
        s.prefix = r.Prefix(offset + 4, "INFO_DST");
        break;
      default:
        break;
    }
    m.submessages.push_back(s);
    offset += s.size;
  }
  return m;
}

double RtpsDuration::Millis() const {
  return static_cast<double>(sec) * 1e3 + static_cast<double>(fraction) * (1e3 / 4294967296.0);
}

std::optional<EndpointInfo> ParseSedpEndpoint(Bytes payload) {
  if (payload.size() < 4) throw WireError("truncated SEDP payload");
  const Reader r(payload);
  const std::uint16_t encapsulation = r.U16(0, /*little=*/false, "encapsulation");
  bool little = false;
  if (encapsulation == 0x0003) {
    little = true;
  } else if (encapsulation != 0x0002) {
    throw WireError("SEDP payload is not PL_CDR_LE or PL_CDR_BE");
  }
  std::optional<Guid> guid;
  std::optional<std::string> topic;
  EndpointInfo info;
  auto string_at = [&](std::size_t offset, std::uint16_t len, const char* what) {
    if (len < 4) throw WireError(std::string(what).append(" parameter too short"));
    const std::uint32_t n = r.U32(offset, little, what);
    if (n > len - 4U) throw WireError(std::string(what).append(" runs past its parameter"));
    const char* chars = reinterpret_cast<const char*>(payload.data() + offset + 4);
    return std::string(chars, strnlen(chars, n));
  };
  auto u32 = [&](std::size_t offset, std::uint16_t len, std::size_t at, const char* what) {
    if (len < at + 4) throw WireError(std::string(what).append(" parameter too short"));
    return r.U32(offset + at, little, what);
  };
  auto duration = [&](std::size_t offset, std::uint16_t len, std::size_t at, const char* what) {
    return RtpsDuration{static_cast<std::int32_t>(u32(offset, len, at, what)),
                        u32(offset, len, at + 4, what)};
  };
  std::size_t offset = 4;
  while (offset < payload.size()) {
    const std::uint16_t pid = r.U16(offset, little, "parameter id");
    const std::uint16_t len = r.U16(offset + 2, little, "parameter length");
    offset += 4;
    if (pid == kPidSentinel) break;
    r.Need(offset, len, "parameter");
    SedpQos& q = info.qos;
    if ((pid & kPidVendorSpecific) == 0) {
      switch (static_cast<std::uint16_t>(pid & 0x3fffU)) {
        case kPidEndpointGuid:
          if (len >= 16) {
            guid = Guid{r.Prefix(offset, "endpoint GUID"), r.Entity(offset + 12, "endpoint GUID")};
          }
          break;
        case kPidTopicName:
          topic = string_at(offset, len, "topic name");
          break;
        case kPidTypeName:
          info.type = string_at(offset, len, "type name");
          break;
        case kPidReliability:
          q.reliability = u32(offset, len, 0, "reliability");
          q.max_blocking = duration(offset, len, 4, "reliability");
          break;
        case kPidDurability:
          q.durability = u32(offset, len, 0, "durability");
          break;
        case kPidHistory:
          q.history = u32(offset, len, 0, "history");
          q.history_depth = static_cast<std::int32_t>(u32(offset, len, 4, "history"));
          break;
        case kPidDeadline:
          q.deadline = duration(offset, len, 0, "deadline");
          break;
        case kPidLiveliness:
          q.liveliness = u32(offset, len, 0, "liveliness");
          q.lease = duration(offset, len, 4, "liveliness");
          break;
        case kPidLatencyBudget:
          q.latency_budget = duration(offset, len, 0, "latency budget");
          break;
        case kPidOwnership:
          q.ownership = u32(offset, len, 0, "ownership");
          break;
        default:
          break;
      }
    }
    offset += len;
  }
  if (!guid || !topic) return std::nullopt;
  info.guid = *guid;
  info.topic = *topic;
  return info;
}

}  // namespace dcada::wire
