// launch plans: every role on exactly one host; errors name the plan file, line and field
#include "common/launch/plan.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/config/temp_dir.h"

namespace dcada::launch {
namespace {

using config::test::ConfigErrorOf;
using config::test::TempDir;

constexpr const char* kTwoHosts =
    "experiment: \"exp.pbtxt\"\n"
    "domain: 42\n"
    "multicast: \"off\"\n"
    "peer: \"10.0.0.1\"\n"
    "peer: \"10.0.0.2\"\n"
    "host { name: \"a\" role: \"sim_server\" role: \"coordinator\" interface: \"eth0\" }\n"
    "host { name: \"b\" role: \"robot0\" role: \"robot1\" role: \"robot2\" role: \"robot3\"\n"
    "       capture: \"eth1\" capture: \"lo\" }\n";

TEST(LaunchPlan, ReadsHostsRolesAndTransport) {
  TempDir dir;
  dir.Write("exp.pbtxt", "seed: 1\n");
  dir.Write("plan.pbtxt", kTwoHosts);
  const LaunchPlan plan = LoadLaunchPlan(dir.path() / "plan.pbtxt");
  EXPECT_EQ(plan.experiment, dir.path() / "exp.pbtxt");  // relative to the plan
  ASSERT_TRUE(plan.domain.has_value());
  EXPECT_EQ(*plan.domain, 42);
  EXPECT_EQ(plan.transport, "udp");  // the default across hosts
  EXPECT_EQ(plan.multicast, "off");
  EXPECT_EQ(plan.peers, (std::vector<std::string>{"10.0.0.1", "10.0.0.2"}));
  ASSERT_EQ(plan.hosts.size(), 2U);
  EXPECT_EQ(plan.Host("a").interface, "eth0");
  EXPECT_EQ(plan.Host("b").capture, (std::vector<std::string>{"eth1", "lo"}));
  EXPECT_EQ(plan.HostOf("coordinator").name, "a");
  EXPECT_EQ(plan.HostOf("robot2").name, "b");
  EXPECT_THROW(plan.Host("c"), std::invalid_argument);
  EXPECT_EQ(RunRoles(), (std::vector<std::string>{"sim_server", "robot0", "robot1", "robot2",
                                                  "robot3", "coordinator"}));
}

TEST(LaunchPlan, ErrorsNameTheFileLineAndField) {
  TempDir dir;
  dir.Write("exp.pbtxt", "seed: 1\n");
  const auto error = [&](const std::string& text) {
    dir.Write("p.pbtxt", text);
    return ConfigErrorOf([&] { LoadLaunchPlan(dir.path() / "p.pbtxt"); });
  };
  const std::string file = (dir.path() / "p.pbtxt").string();
  const std::string all =
      "role: \"sim_server\" role: \"coordinator\" role: \"robot0\" role: \"robot1\" "
      "role: \"robot2\" role: \"robot3\"";
  EXPECT_EQ(error("experiment: \"exp.pbtxt\"\nhost { name: \"a\" role: \"sim_server\" }\n"),
            file + ":2:1: field 'host': no host runs 'robot0'; every role of a run needs one");
  EXPECT_NE(error("experiment: \"exp.pbtxt\"\nhost { name: \"a\" " + all +
                  " }\nhost { name: \"b\" role: \"robot1\" }\n")
                .find("'robot1' is already on another host"),
            std::string::npos);
  EXPECT_NE(error("experiment: \"exp.pbtxt\"\nhost { name: \"a\" " + all + " role: \"robot9\" }\n")
                .find("unknown role 'robot9'; allowed: sim_server, robot0"),
            std::string::npos);
  EXPECT_NE(
      error("experiment: \"exp.pbtxt\"\nhost { name: \"a\" " + all + " }\nhost { name: \"a\" }\n")
          .find("duplicate host name 'a'"),
      std::string::npos);
  EXPECT_NE(error("experiment: \"nope.pbtxt\"\nhost { name: \"a\" " + all + " }\n")
                .find("nope.pbtxt': no such file"),
            std::string::npos);
  EXPECT_EQ(error("experiment: \"exp.pbtxt\"\ndomain: 500\nhost { name: \"a\" " + all + " }\n"),
            file + ":2:1: field 'domain': 500 is out of range; allowed 0..232");
}

}  // namespace
}  // namespace dcada::launch
