// the Cyclone DDS part of the transport section: user XML files, env, interface, peers,
// multicast and message size; errors name the flag or file and field, and what is allowed
#include <gtest/gtest.h>

#include <string>

#include "common/config/experiment.h"
#include "common/config/transport.h"
#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

using test::ConfigErrorOf;

TEST(CycloneTransport, FilesEnvAndNetworkSettingsResolveAndRoundTrip) {
  test::TempDir dir;
  dir.Write("cyclone.xml", "<CycloneDDS/>\n");
  Overrides o;
  o.transport = (dir.path() / "cyclone.xml").string();
  o.interface = "eth0";
  o.peers = std::vector<std::string>{"10.0.0.1", "robots.local"};
  o.multicast = "off";
  o.max_message_size = 8972;
  const Experiment e = LoadExperiment(std::nullopt, o);
  EXPECT_TRUE(IsTransportFile(e.transport.profile));
  EXPECT_EQ(e.transport.interface, "eth0");
  EXPECT_EQ(e.transport.peers, (std::vector<std::string>{"10.0.0.1", "robots.local"}));
  EXPECT_EQ(e.transport.multicast, "off");
  EXPECT_EQ(e.transport.max_message_size, 8972);
  EXPECT_EQ(LoadExperimentText(ExperimentToText(e), "resolved"), e);

  Overrides env;
  env.transport = "env";
  EXPECT_EQ(LoadExperiment(std::nullopt, env).transport.profile, "env");
}

TEST(CycloneTransport, DefaultsLeaveTheResolvedTextAsBefore) {
  // an experiment that does not use the new fields resolves to the text (and config hash) it
  // had before they existed
  const std::string text = ExperimentToText(LoadExperiment(std::nullopt));
  for (const char* field : {"interface", "peer", "multicast", "max_message_size"}) {
    EXPECT_EQ(text.find(std::string(field) + ":"), std::string::npos) << field;
  }
}

TEST(CycloneTransport, HostSettingsAreNotPartOfTheIdentity) {
  Overrides a;
  a.transport = "udp";
  a.interface = "veth-a";
  Overrides b;
  b.transport = "udp";
  b.interface = "veth-b";
  b.peers = std::vector<std::string>{"10.1.1.1"};
  const Experiment ea = LoadExperiment(std::nullopt, a);
  const Experiment eb = LoadExperiment(std::nullopt, b);
  EXPECT_NE(ExperimentToText(ea), ExperimentToText(eb));
  EXPECT_EQ(ExperimentIdentityText(ea), ExperimentIdentityText(eb));
  Overrides other_seed = b;
  other_seed.seed = 99;
  EXPECT_NE(ExperimentIdentityText(ea),
            ExperimentIdentityText(LoadExperiment(std::nullopt, other_seed)));
}

TEST(CycloneTransport, ErrorsNameTheFlagAndWhatIsAllowed) {
  Overrides o;
  o.transport = "/no/such/cyclone.xml";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, o); }),
            "--transport: '/no/such/cyclone.xml': no such file (a Cyclone DDS XML file; or a "
            "shipped profile: loopback, lossy_1, lossy_20, lossy_5, udp, or env)");
  Overrides pinned;
  pinned.interface = "eth0";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, pinned); }),
            "--interface: the profile 'loopback' pins its interface; choose the profile 'udp' "
            "or a Cyclone XML file to pick one");
  Overrides lonely;
  lonely.transport = "udp";
  lonely.multicast = "off";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, lonely); }),
            "--multicast: off without a peer: the processes would find no one; give every host "
            "as a peer (--peer)");
  Overrides lo_multicast;
  lo_multicast.multicast = "on";
  EXPECT_NE(ConfigErrorOf([&] {
              LoadExperiment(std::nullopt, lo_multicast);
            }).find("runs on loopback, which has no multicast"),
            std::string::npos);
  Overrides injection;
  injection.transport = "udp";
  injection.interface = "eth0\"/><x";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, injection); }),
            "--interface: letters, digits and . - _ : % only (an interface or host)");
  Overrides small;
  small.transport = "udp";
  small.max_message_size = 500;
  EXPECT_NE(ConfigErrorOf([&] { LoadExperiment(std::nullopt, small); }).find("1400..65000"),
            std::string::npos);
  test::TempDir dir;
  dir.Write("t.pbtxt", "transport {\n  profile: \"udp\"\n  peer: \"a b\"\n}\n");
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(dir.path() / "t.pbtxt"); }),
            (dir.path() / "t.pbtxt").string() +
                ":3:3: field 'transport.peer[0]': letters, digits and . - _ : % only (an "
                "interface or host)");
}

}  // namespace
}  // namespace dcada::config
