#pragma once
// The Cyclone DDS configuration a node creates its domain with: the transport profile (shipped,
// a user's XML file, or CYCLONEDDS_URI) followed by what dcada adds to it (the chosen interface,
// peers and multicast, a maximum message size within the interface's MTU, the discovery
// headroom of a run); docs/DISTRIBUTED.md §Transport configuration. No Cyclone calls here.

#include <string>
#include <vector>

#include "common/config/transport.h"

namespace dcada::dds {

/// The participant indices a run's domain gives out: six processes plus observers (tests,
/// tools), without flooding discovery (each round sends to every index up to this).
inline constexpr int kMaxAutoParticipantIndex = 15;

struct DomainConfig {
  /// What dds_create_domain gets: the base, then dcada's fragment (later settings win; lists
  /// such as peers and interfaces add up), comma-separated like CYCLONEDDS_URI.
  std::string text;
  std::string base;                ///< "profile 'loopback'", "file /a/b.xml", "CYCLONEDDS_URI=..."
  std::vector<std::string> added;  ///< each setting dcada adds, for the log
};

/// Reads an interface's MTU (from /sys/class/net/<name>/mtu); 0 when unknown.
using MtuLookup = int (*)(const std::string& interface);
int SystemMtu(const std::string& interface);

/// The configuration for `t`. `env_uri` is this process's CYCLONEDDS_URI (null when unset),
/// used by the profile "env" only; `secured`: the participant uses DDS Security, whose
/// overhead Cyclone adds beyond MaxMessageSize (a size derived from an MTU leaves room for it).
/// Throws std::invalid_argument when "env" finds no CYCLONEDDS_URI.
DomainConfig MakeDomainConfig(const config::TransportParams& t, const char* env_uri,
                              MtuLookup mtu = &SystemMtu, bool secured = false);

/// One line for the log: "profile 'udp'; dcada adds: interface veth0, ..."
std::string DescribeDomainConfig(const DomainConfig& c);

}  // namespace dcada::dds
