#pragma once
// Reading pcap files with libpcap into the UDP datagrams the analysis needs, IPv4 fragments
// reassembled; several files (captures of several interfaces or hosts) merged in time order.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/wire/ipv4_reassembly.h"

namespace dcada::wire {

/// One captured UDP datagram (its payload copied out of the frame, or reassembled).
struct Datagram {
  double time_s = 0;  ///< capture timestamp (of the last fragment when reassembled)
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  std::vector<std::uint8_t> payload;
};

/// What one file held.
struct CaptureSource {
  std::string path;
  int link_type = 0;
  std::uint64_t frames = 0;
  std::uint64_t datagrams = 0;
};

struct CaptureFile {
  int link_type = 0;                 ///< of the first file
  std::uint64_t frames = 0;          ///< every frame of every file
  std::uint64_t skipped_frames = 0;  ///< not IPv4/UDP (IPv6, other protocols)
  FragmentStats fragments;           ///< IPv4 fragments of UDP, reassembled per file
  std::vector<CaptureSource> sources;
  std::vector<Datagram> datagrams;  ///< in capture-time order (stable across files)
};

/// Reads every frame of `path` (pcap or pcapng via pcap_open_offline). Throws
/// std::runtime_error naming the file when it cannot be opened, its link type is unsupported
/// or a frame is truncated.
CaptureFile ReadCaptureFile(const std::filesystem::path& path);

/// Reads several files (each reassembled on its own: fragments never span captures) and
/// merges their datagrams in time order. Each datagram counts once per file it is in: capture
/// each host's outgoing traffic only (docs/WIRE.md §Several interfaces and hosts).
CaptureFile ReadCaptureFiles(const std::vector<std::filesystem::path>& paths);

}  // namespace dcada::wire
