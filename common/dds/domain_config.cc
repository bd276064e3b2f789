#include "common/dds/domain_config.h"

#include <arpa/inet.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace dcada::dds {
namespace {

constexpr int kIpv4UdpHeaders = 28;    // the IPv4 header without options and the UDP header
constexpr int kSecurityMargin = 72;    // room for DDS Security's overhead beyond MaxMessageSize
constexpr int kFragmentHeaders = 200;  // a DATA_FRAG's RTPS, INFO and security headers
constexpr int kMinMtu = 1280;          // IPv6's minimum: below it dcada derives no size

bool IsIpv4Address(const std::string& s) {
  in_addr a{};
  return ::inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

int SystemMtu(const std::string& interface) {
  if (interface.find('/') != std::string::npos) return 0;
  std::ifstream in("/sys/class/net/" + interface + "/mtu");
  int mtu = 0;
  return in >> mtu ? mtu : 0;
}

DomainConfig MakeDomainConfig(const config::TransportParams& t, const char* env_uri, MtuLookup mtu,
                              bool secured) {
  DomainConfig c;
  std::string base;
  if (t.profile == config::kEnvProfile) {
    if (env_uri == nullptr || *env_uri == '\0') {
      throw std::invalid_argument(
          "transport profile 'env' takes the Cyclone DDS configuration from CYCLONEDDS_URI, "
          "which is not set in this process's environment");
    }
    base = env_uri;
    c.base = std::string("CYCLONEDDS_URI=") + env_uri;
  } else if (config::IsTransportFile(t.profile)) {
    const std::string path = std::filesystem::absolute(t.profile).string();
    base = "file://" + path;
    c.base = "file " + path;
  } else {
    base = std::string(config::TransportProfileXml(t.profile));
    c.base = "profile '" + t.profile + "'";
  }

  std::string general;
  if (!t.interface.empty()) {
    const char* attr = IsIpv4Address(t.interface) ? "address" : "name";
    general += "<Interfaces><NetworkInterface " + std::string(attr) + "=\"" + t.interface +
               "\"/></Interfaces>";
    c.added.push_back("interface " + t.interface);
  }
  if (!t.multicast.empty()) {
    general += "<AllowMulticast>" + std::string(t.multicast == "on" ? "true" : "false") +
               "</AllowMulticast>";
    c.added.push_back("multicast " + t.multicast);
  }
  int max_message = t.max_message_size;
  std::string why;
  // (a user's file or CYCLONEDDS_URI sets its own sizes: dcada derives none for it)
  const bool shipped = t.profile != config::kEnvProfile && !config::IsTransportFile(t.profile);
  int fragment = 0;
  if (max_message == 0 && shipped && !t.interface.empty() && !IsIpv4Address(t.interface)) {
    const int m = mtu(t.interface);
    if (m >= kMinMtu) {
      max_message = m - kIpv4UdpHeaders;
      why = " (MTU " + std::to_string(m) + " of " + t.interface + " less 28";
      if (secured) {
        // Cyclone 0.10 adds DDS Security's prefixes and signatures after sizing a message:
        // up to 36 bytes over MaxMessageSize were measured with sign (docs/DISTRIBUTED.md)
        max_message -= kSecurityMargin;
        fragment = max_message - kFragmentHeaders;
        why += " and " + std::to_string(kSecurityMargin) + " for DDS Security";
      }
      why += ")";
    }
  }
  if (max_message > 0) {
    general += "<MaxMessageSize>" + std::to_string(max_message) + "B</MaxMessageSize>";
    c.added.push_back("MaxMessageSize " + std::to_string(max_message) + " B" + why);
  }
  if (fragment > 0) {
    general += "<FragmentSize>" + std::to_string(fragment) + "B</FragmentSize>";
    c.added.push_back("FragmentSize " + std::to_string(fragment) + " B");
  }
  std::string discovery;
  if (!t.peers.empty()) {
    discovery += "<Peers>";
    for (const std::string& p : t.peers) discovery += "<Peer Address=\"" + p + "\"/>";
    discovery += "</Peers>";
    std::string list;
    for (const std::string& p : t.peers) list += (list.empty() ? "" : " ") + p;
    c.added.push_back("peers " + list);
  }
  // a user's configuration gets the discovery a run needs: unicast peers are found only at the
  // ports of participant indices, and six processes need more than Cyclone's default 9
  if (t.profile == config::kEnvProfile || config::IsTransportFile(t.profile)) {
    discovery += "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>" +
                 std::to_string(kMaxAutoParticipantIndex) + "</MaxAutoParticipantIndex>";
    c.added.push_back("ParticipantIndex auto, MaxAutoParticipantIndex " +
                      std::to_string(kMaxAutoParticipantIndex));
  }
  c.text = base;
  if (!general.empty() || !discovery.empty()) {
    c.text += ",<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\">";
    if (!general.empty()) c.text += "<General>" + general + "</General>";
    if (!discovery.empty()) c.text += "<Discovery>" + discovery + "</Discovery>";
    c.text += "</Domain></CycloneDDS>";
  }
  return c;
}

std::string DescribeDomainConfig(const DomainConfig& c) {
  std::string s = c.base;
  if (c.added.empty()) return s + " as it is";
  s += "; dcada adds: ";
  for (std::size_t i = 0; i < c.added.size(); ++i) s += (i > 0 ? ", " : "") + c.added[i];
  return s;
}

}  // namespace dcada::dds
