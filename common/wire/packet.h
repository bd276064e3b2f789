#pragma once
// Link-layer, IPv4 and UDP decoding of captured frames (pure, byte spans in).

#include <array>
#include <cstdint>
#include <optional>

#include "common/wire/rtps.h"

namespace dcada::wire {

/// libpcap link types understood here (values of DLT_* / LINKTYPE_*).
inline constexpr int kLinkNull = 0;         ///< DLT_NULL: 4-byte address family, host order
inline constexpr int kLinkEthernet = 1;     ///< DLT_EN10MB (loopback: a fake 14-byte header)
inline constexpr int kLinkRaw = 101;        ///< LINKTYPE_RAW: IPv4 directly
inline constexpr int kLinkLoop = 108;       ///< DLT_LOOP: 4-byte address family, network order
inline constexpr int kLinkLinuxSll = 113;   ///< DLT_LINUX_SLL: 16-byte cooked header
inline constexpr int kLinkLinuxSll2 = 276;  ///< DLT_LINUX_SLL2: 20-byte cooked header

inline constexpr std::uint8_t kIpProtoUdp = 17;

/// One IPv4 packet of a frame; `payload` (what follows the IP header) points into the frame.
struct Ipv4View {
  std::array<std::uint8_t, 4> src{};
  std::array<std::uint8_t, 4> dst{};
  std::uint16_t id = 0;
  std::uint8_t protocol = 0;
  std::uint32_t fragment_offset = 0;  ///< in bytes (the header's 13-bit field times 8)
  bool more_fragments = false;        ///< the MF bit
  Bytes payload;
  bool IsFragment() const { return more_fragments || fragment_offset != 0; }
};

/// One UDP datagram of a frame; `payload` points into the frame.
struct UdpView {
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  Bytes payload;
};

/// True when `link_type` is one DecodeUdp understands.
bool SupportedLinkType(int link_type);

/// The IPv4 packet in a frame; nullopt for other network protocols (IPv6, ARP). Throws
/// WireError when the frame is truncated (e.g. by a short snap length) or the header malformed.
std::optional<Ipv4View> DecodeIpv4(int link_type, Bytes frame);

/// The UDP datagram of a whole (unfragmented or reassembled) IPv4 payload. Throws WireError on
/// a truncated header or a length past the end.
UdpView DecodeUdpPayload(Bytes ip_payload);

/// The UDP datagram in an IPv4 frame; nullopt for anything else (other protocols, IPv6, IP
/// fragments: those go through Ipv4Reassembler). Throws WireError when the frame is truncated.
std::optional<UdpView> DecodeUdp(int link_type, Bytes frame);

}  // namespace dcada::wire
