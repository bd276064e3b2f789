#include "common/wire/packet.h"

#include <algorithm>

namespace dcada::wire {
namespace {

constexpr std::uint16_t kEtherIpv4 = 0x0800;

std::uint16_t Be16(Bytes b, std::size_t offset) {
  return static_cast<std::uint16_t>((b[offset] << 8) | b[offset + 1]);
}

// the offset of the IPv4 header in the frame, nullopt when the frame is not IPv4
std::optional<std::size_t> Ipv4Offset(int link_type, Bytes frame) {
  auto need = [&](std::size_t n) {
    if (frame.size() < n) throw WireError("truncated link-layer header");
  };
  switch (link_type) {
    case kLinkEthernet:
      need(14);
      if (Be16(frame, 12) != kEtherIpv4) return std::nullopt;
      return 14;
    case kLinkLinuxSll:
      need(16);
      if (Be16(frame, 14) != kEtherIpv4) return std::nullopt;
      return 16;
    case kLinkLinuxSll2:
      need(20);
      if (Be16(frame, 0) != kEtherIpv4) return std::nullopt;
      return 20;
    case kLinkNull:
    case kLinkLoop: {
      need(4);
      // AF_INET is 2 on every system; accept either byte order
      const bool inet = (frame[0] == 2 && frame[1] == 0 && frame[2] == 0 && frame[3] == 0) ||
                        (frame[0] == 0 && frame[1] == 0 && frame[2] == 0 && frame[3] == 2);
      if (!inet) return std::nullopt;
      return 4;
    }
    case kLinkRaw:
      return 0;
    default:
      throw WireError("unsupported link type " + std::to_string(link_type));
  }
}

}  // namespace

bool SupportedLinkType(int link_type) {
  return link_type == kLinkNull || link_type == kLinkEthernet || link_type == kLinkRaw ||
         link_type == kLinkLoop || link_type == kLinkLinuxSll || link_type == kLinkLinuxSll2;
}

std::optional<Ipv4View> DecodeIpv4(int link_type, Bytes frame) {
  const auto ip = Ipv4Offset(link_type, frame);
  if (!ip) return std::nullopt;
  if (frame.size() < *ip + 20) throw WireError("truncated IPv4 header");
  const Bytes p = frame.subspan(*ip);
  if ((p[0] >> 4) != 4) return std::nullopt;
  const std::size_t ihl = std::size_t{p[0] & 0x0fU} * 4;
  const std::size_t total = Be16(p, 2);
  if (ihl < 20 || total < ihl) throw WireError("malformed IPv4 header");
  if (p.size() < total) throw WireError("truncated IPv4 packet (snap length?)");
  Ipv4View v;
  std::copy_n(p.begin() + 12, 4, v.src.begin());
  std::copy_n(p.begin() + 16, 4, v.dst.begin());
  v.id = Be16(p, 4);
  v.protocol = p[9];
  const std::uint16_t flags_offset = Be16(p, 6);
  v.more_fragments = (flags_offset & 0x2000U) != 0;
  v.fragment_offset = std::uint32_t{flags_offset & 0x1fffU} * 8;
  v.payload = p.subspan(ihl, total - ihl);
  return v;
}

UdpView DecodeUdpPayload(Bytes ip_payload) {
  if (ip_payload.size() < 8) throw WireError("truncated UDP header");
  const std::size_t length = Be16(ip_payload, 4);
  if (length < 8 || length > ip_payload.size()) throw WireError("malformed UDP length");
  return UdpView{Be16(ip_payload, 0), Be16(ip_payload, 2), ip_payload.subspan(8, length - 8)};
}

std::optional<UdpView> DecodeUdp(int link_type, Bytes frame) {
  const auto ip = DecodeIpv4(link_type, frame);
  if (!ip || ip->protocol != kIpProtoUdp || ip->IsFragment()) return std::nullopt;
  return DecodeUdpPayload(ip->payload);
}

}  // namespace dcada::wire
