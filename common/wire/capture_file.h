#pragma once
// Reading a pcap file with libpcap into the UDP datagrams the analysis needs.

#include <cstdint>
#include <filesystem>
#include <vector>

namespace dcada::wire {

/// One captured UDP datagram (its payload copied out of the frame).
struct Datagram {
  double time_s = 0;  ///< capture timestamp
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
};

struct CaptureFile {
  int link_type = 0;
  std::uint64_t frames = 0;          ///< every frame in the file
  std::uint64_t skipped_frames = 0;  ///< not IPv4/UDP (IPv6, other protocols, IP fragments)
  std::vector<Datagram> datagrams;
};

/// Reads every frame of `path` (pcap or pcapng via pcap_open_offline). Throws
/// std::runtime_error naming the file when it cannot be opened, its link type is unsupported
/// or a frame is truncated.
CaptureFile ReadCaptureFile(const std::filesystem::path& path);

}  // namespace dcada::wire
