// internal: the Cyclone DDS part of an experiment's transport section (profile, interface,
// peers, multicast, maximum message size), checked and converted; docs/DISTRIBUTED.md
// §Transport configuration
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "common/config/internal/transport_fields.h"

namespace dcada::config {

bool IsTransportFile(std::string_view profile) {
  constexpr std::string_view kXml = ".xml";
  return profile.size() > kXml.size() && profile.substr(profile.size() - kXml.size()) == kXml;
}

bool ProfilePinsInterface(std::string_view profile) {
  if (IsTransportFile(profile) || profile == kEnvProfile) return false;
  return TransportProfileXml(profile).find("<NetworkInterface") != std::string_view::npos;
}

namespace internal {
namespace {

// names and addresses only: a value goes into an XML attribute
bool PlainToken(std::string_view s) {
  return !s.empty() && s.size() <= 255 && std::all_of(s.begin(), s.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '.' || ch == '-' ||
           ch == '_' || ch == ':' || ch == '%';
  });
}

constexpr const char* kTokenRule = "letters, digits and . - _ : % only (an interface or host)";

}  // namespace

void ResolveCyclone(const Checker& c, TransportParams* t) {
  t->profile = c.String("profile");
  if (IsTransportFile(t->profile)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(t->profile, ec)) {
      c.Fail("profile", "'" + t->profile +
                            "': no such file (a Cyclone DDS XML file; or a shipped profile: " +
                            JoinNames(TransportProfileNames()) + ", or env)");
    }
  } else if (t->profile != kEnvProfile) {
    std::vector<std::string> allowed = TransportProfileNames();
    allowed.emplace_back(kEnvProfile);
    c.OneOf("profile", allowed);
  }
  t->interface = c.String("interface", Presence::kOptional);
  if (!t->interface.empty() && !PlainToken(t->interface)) c.Fail("interface", kTokenRule);
  if (!t->interface.empty() && ProfilePinsInterface(t->profile)) {
    c.Fail("interface", "the profile '" + t->profile +
                            "' pins its interface; choose the profile 'udp' or a Cyclone XML "
                            "file to pick one");
  }
  t->peers = c.Strings("peer");
  for (std::size_t i = 0; i < t->peers.size(); ++i) {
    if (!PlainToken(t->peers[i])) c.FailAt("peer", static_cast<int>(i), kTokenRule);
  }
  t->multicast = c.OneOf("multicast", {"", "on", "off"}, Presence::kOptional);
  if (t->multicast == "on" && ProfilePinsInterface(t->profile)) {
    c.Fail("multicast", "the profile '" + t->profile +
                            "' runs on loopback, which has no multicast; choose the profile "
                            "'udp' or a Cyclone XML file");
  }
  if (t->multicast == "off" && t->peers.empty() && !ProfilePinsInterface(t->profile)) {
    c.Fail("multicast",
           "off without a peer: the processes would find no one; give every host as a peer "
           "(--peer)");
  }
  t->max_message_size =
      static_cast<int>(c.Int("max_message_size", {0, 65000}, Presence::kOptional));
  if (t->max_message_size != 0 && t->max_message_size < 1400) {
    c.Fail("max_message_size", "allowed 0 (the profile's or the interface's MTU) or 1400..65000");
  }
}

void CycloneToProto(const TransportParams& t, schema::TransportConfig* p) {
  p->set_profile(t.profile);
  // left out when they keep the profile's settings, so that existing configs resolve to the
  // same text (and the same config hash) as before these fields existed
  if (!t.interface.empty()) p->set_interface(t.interface);
  for (const std::string& peer : t.peers) p->add_peer(peer);
  if (!t.multicast.empty()) p->set_multicast(t.multicast);
  if (t.max_message_size != 0) p->set_max_message_size(t.max_message_size);
}

}  // namespace internal
}  // namespace dcada::config
