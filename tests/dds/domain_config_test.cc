// The Cyclone DDS configuration of a run's domain: what dcada adds to each kind of profile,
// and that Cyclone itself reads the combination as intended (a real domain, its config trace)
#include "common/dds/domain_config.h"

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/config/experiment.h"
#include "common/config/transport.h"
#include "common/dds/dds_support.h"

namespace dcada::dds {
namespace {

int Mtu1500(const std::string& /*interface*/) { return 1500; }
int NoMtu(const std::string& /*interface*/) { return 0; }

config::TransportParams Udp() {
  config::TransportParams t;
  t.profile = "udp";
  return t;
}

bool Has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// what dcada adds after the shipped profile's text
std::string Added(const DomainConfig& c, const config::TransportParams& t) {
  return c.text.substr(config::TransportProfileXml(t.profile).size());
}

TEST(DomainConfig, ShippedProfileAsItIs) {
  config::TransportParams t;
  t.profile = "loopback";
  const DomainConfig c = MakeDomainConfig(t, nullptr, &Mtu1500);
  EXPECT_EQ(c.text, std::string(config::TransportProfileXml("loopback")));
  EXPECT_TRUE(c.added.empty());
  EXPECT_EQ(DescribeDomainConfig(c), "profile 'loopback' as it is");
}

TEST(DomainConfig, InterfaceGetsItsMtu) {
  config::TransportParams t = Udp();
  t.interface = "veth0";
  const DomainConfig c = MakeDomainConfig(t, nullptr, &Mtu1500);
  EXPECT_TRUE(c.text.rfind(std::string(config::TransportProfileXml("udp")), 0) == 0);
  EXPECT_TRUE(Has(c.text, "<NetworkInterface name=\"veth0\"/>")) << c.text;
  EXPECT_TRUE(Has(c.text, "<MaxMessageSize>1472B</MaxMessageSize>")) << c.text;
  EXPECT_FALSE(Has(c.text, "ParticipantIndex>auto</ParticipantIndex><Max"))
      << "a shipped profile sets its own discovery";
  EXPECT_EQ(DescribeDomainConfig(c),
            "profile 'udp'; dcada adds: interface veth0, MaxMessageSize 1472 B (MTU 1500 of "
            "veth0 less 28)");
  // no MTU known, an address instead of a name, or a size given: no derived size
  EXPECT_FALSE(Has(Added(MakeDomainConfig(t, nullptr, &NoMtu), t), "MaxMessageSize"));
  t.interface = "10.0.0.1";
  const DomainConfig by_address = MakeDomainConfig(t, nullptr, &Mtu1500);
  EXPECT_TRUE(Has(by_address.text, "<NetworkInterface address=\"10.0.0.1\"/>"));
  EXPECT_FALSE(Has(Added(by_address, t), "MaxMessageSize"));
  // DDS Security's overhead comes on top of Cyclone's sizes: room is left for it
  t.interface = "veth0";
  const DomainConfig secured = MakeDomainConfig(t, nullptr, &Mtu1500, true);
  EXPECT_TRUE(Has(secured.text, "<MaxMessageSize>1400B</MaxMessageSize>")) << secured.text;
  EXPECT_TRUE(Has(secured.text, "<FragmentSize>1200B</FragmentSize>"));
  // a user's file keeps its own sizes
  config::TransportParams file = t;
  file.profile = "/etc/cyclone.xml";
  EXPECT_FALSE(Has(MakeDomainConfig(file, nullptr, &Mtu1500).text, "MaxMessageSize"));
  t.max_message_size = 9000;
  EXPECT_TRUE(Has(MakeDomainConfig(t, nullptr, &Mtu1500).text, "<MaxMessageSize>9000B<"));
}

TEST(DomainConfig, MulticastAndPeers) {
  config::TransportParams t = Udp();
  t.multicast = "off";
  t.peers = {"10.0.0.1", "hostb"};
  const DomainConfig c = MakeDomainConfig(t, nullptr, &Mtu1500);
  EXPECT_TRUE(Has(c.text, "<AllowMulticast>false</AllowMulticast>"));
  EXPECT_TRUE(Has(c.text, "<Peers><Peer Address=\"10.0.0.1\"/><Peer Address=\"hostb\"/></Peers>"));
  t.multicast = "on";
  EXPECT_TRUE(Has(MakeDomainConfig(t, nullptr, &Mtu1500).text, "<AllowMulticast>true<"));
}

TEST(DomainConfig, UserConfigsGetTheDiscoveryHeadroom) {
  config::TransportParams t;
  t.profile = "/etc/my/cyclone.xml";
  const DomainConfig file = MakeDomainConfig(t, nullptr, &Mtu1500);
  EXPECT_TRUE(file.text.rfind("file:///etc/my/cyclone.xml,<CycloneDDS", 0) == 0) << file.text;
  EXPECT_TRUE(Has(file.text, "<ParticipantIndex>auto</ParticipantIndex>"));
  EXPECT_TRUE(Has(file.text, "<MaxAutoParticipantIndex>15</MaxAutoParticipantIndex>"));
  EXPECT_EQ(file.base, "file /etc/my/cyclone.xml");

  t.profile = "env";
  EXPECT_THROW(MakeDomainConfig(t, nullptr, &Mtu1500), std::invalid_argument);
  EXPECT_THROW(MakeDomainConfig(t, "", &Mtu1500), std::invalid_argument);
  const DomainConfig env = MakeDomainConfig(t, "file:///a.xml,file:///b.xml", &Mtu1500);
  EXPECT_TRUE(env.text.rfind("file:///a.xml,file:///b.xml,<CycloneDDS", 0) == 0);
  EXPECT_EQ(env.base, "CYCLONEDDS_URI=file:///a.xml,file:///b.xml");
}

// Cyclone reads the user's file first and dcada's fragment after it: the fragment's settings
// win, the user's others stay (checked in Cyclone's own config trace)
TEST(DomainConfig, CycloneAppliesTheCombination) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dcada-domcfg-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path xml = dir / "user.xml";
  const std::filesystem::path trace = dir / "trace.log";
  {
    std::ofstream out(xml);
    out << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
           "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>true</AllowMulticast><MaxMessageSize>4000B</MaxMessageSize>"
           "</General><Discovery><ParticipantIndex>none</ParticipantIndex></Discovery>"
           "<Tracing><Verbosity>config</Verbosity><OutputFile>"
        << trace.string() << "</OutputFile></Tracing></Domain></CycloneDDS>\n";
  }
  config::TransportParams t;
  t.profile = xml.string();
  t.multicast = "off";
  t.peers = {"127.0.0.1"};
  const DomainConfig c = MakeDomainConfig(t, nullptr, &Mtu1500);
  {
    const Participant p(231, c.text);
    EXPECT_GT(p.get(), 0);
  }
  std::ifstream in(trace);
  const std::string log{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_TRUE(Has(log, "Domain/General/AllowMulticast/#text: false")) << log.substr(0, 2000);
  EXPECT_TRUE(Has(log, "Domain/General/MaxMessageSize/#text: 4000 B"));
  EXPECT_TRUE(Has(log, "Domain/Discovery/ParticipantIndex/#text: auto"));
  EXPECT_TRUE(Has(log, "Domain/Discovery/MaxAutoParticipantIndex/#text: 15"));
  EXPECT_TRUE(Has(log, "Domain/Discovery/Peers/Peer[@Address]: 127.0.0.1"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dcada::dds
