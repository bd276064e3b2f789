#pragma once
// Test support: classic pcap files read and written byte by byte (no libpcap), and IPv4
// fragmentation of their frames at a given MTU, as a sending kernel does it (RFC 791).

#include <cstdint>
#include <filesystem>
#include <vector>

namespace dcada::wire::testing {

struct PcapRecord {
  std::uint32_t ts_sec = 0;
  std::uint32_t ts_usec = 0;
  std::vector<std::uint8_t> data;
};

struct PcapFile {
  std::vector<std::uint8_t> header;  ///< the 24-byte global header (little-endian, usec)
  std::vector<PcapRecord> records;
};

/// Throws std::runtime_error naming the file unless it is a little-endian microsecond pcap.
PcapFile ReadPcap(const std::filesystem::path& path);
void WritePcap(const std::filesystem::path& path, const PcapFile& file);

/// The IPv4 fragments of one frame (`link_bytes` of link header, then IPv4) whose IP packet is
/// longer than `mtu`: each fragment carries the link header, the IP header and at most
/// (mtu - header) / 8 * 8 payload bytes; `reverse` sends them last first. A frame that fits
/// is returned as it is.
std::vector<std::vector<std::uint8_t>> FragmentFrame(const std::vector<std::uint8_t>& frame,
                                                     std::size_t link_bytes, std::size_t mtu,
                                                     bool reverse = false);

struct FragmentCounts {
  std::uint64_t datagrams_fragmented = 0;
  std::uint64_t fragments = 0;
};

/// Fragments every frame of a DLT_EN10MB capture (lo's fake Ethernet header) at `mtu`; the
/// fragments keep their frame's timestamp.
FragmentCounts FragmentPcap(const std::filesystem::path& in, const std::filesystem::path& out,
                            std::size_t mtu, bool reverse = false);

}  // namespace dcada::wire::testing
