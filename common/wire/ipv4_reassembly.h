#pragma once
// Reassembly of IPv4 fragments (RFC 791) as the receiving kernel does it: fragments of one
// datagram share (source, destination, identification, protocol); each carries its byte
// offset, the last one has MF clear and so gives the total length. Pure: fragments in,
// whole IP payloads out; what never completes is counted, never silently dropped.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "common/wire/packet.h"

namespace dcada::wire {

/// What reassembly did over a capture (docs/WIRE.md §Decoding).
struct FragmentStats {
  std::uint64_t fragments = 0;              ///< IPv4 fragments of UDP datagrams seen
  std::uint64_t reassembled_datagrams = 0;  ///< datagrams rebuilt from fragments
  std::uint64_t reassembled_fragments = 0;  ///< the fragments they were made of
  std::uint64_t duplicate_fragments = 0;    ///< a fragment whose offset was already held
  /// datagrams whose fragments never all arrived (by the end of the capture or within the
  /// timeout): their bytes are missing from the analysis, which is then invalid
  std::uint64_t incomplete_datagrams = 0;
  std::uint64_t incomplete_fragments = 0;
  std::uint64_t incomplete_bytes = 0;  ///< IP payload bytes of those fragments
  /// fragments of datagrams whose first fragment (offset 0, the one with the UDP header) is
  /// not in the capture: a port filter cannot see the port of a later fragment, so a capture
  /// of one domain also takes other datagrams' later fragments; not the capture's, not counted
  std::uint64_t foreign_fragments = 0;
  std::uint64_t foreign_bytes = 0;
  FragmentStats& operator+=(const FragmentStats& o);
};

class Ipv4Reassembler {
 public:
  /// `timeout_s`: capture time after a datagram's first fragment when it is given up (Linux's
  /// default ipfrag_time is 30 s); it also frees the identification for reuse.
  explicit Ipv4Reassembler(double timeout_s = 30.0) : timeout_s_(timeout_s) {}

  /// Adds one fragment seen at `time_s`; returns the whole IP payload (UDP header included)
  /// when this fragment completes its datagram.
  std::optional<std::vector<std::uint8_t>> Add(double time_s, const Ipv4View& fragment);
  /// The end of the capture: every datagram still incomplete is counted as such (or as
  /// foreign without its first fragment).
  void Finish();
  const FragmentStats& stats() const { return stats_; }

 private:
  using Key = std::tuple<std::array<std::uint8_t, 4>, std::array<std::uint8_t, 4>, std::uint16_t,
                         std::uint8_t>;
  struct Pending {
    double first_time_s = 0;
    std::optional<std::size_t> total;  ///< known once the fragment with MF clear arrived
    std::map<std::size_t, std::vector<std::uint8_t>> parts;  ///< by byte offset
  };
  void Abandon(const Pending& p);
  static std::optional<std::vector<std::uint8_t>> Assemble(const Pending& p);

  double timeout_s_;
  std::map<Key, Pending> pending_;
  FragmentStats stats_;
};

}  // namespace dcada::wire
