// Runs split across hosts by a launch plan (docs/DISTRIBUTED.md §Across hosts), here two
// launchers on one machine (loopback), each with its own copy of the experiment and its own
// run directory: the split run gives the in-process episodes; a host whose experiment differs
// is refused by name before the run starts. (Across network namespaces with a 1500-byte MTU:
// deploy/netns_testbed.sh, test multihost_netns.)
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/dds/process_test_util.h"

namespace dcada::dds {
namespace {

namespace fs = std::filesystem;
using test::Child;
using test::Dcada;
using test::ProcessesMentioning;
using test::ReadFile;
using test::TempDir;
using test::TestDomain;

// one host's files: its own copy of the plan and of the experiment, with `seed`
fs::path WriteHost(const fs::path& dir, std::uint32_t domain, int seed) {
  fs::create_directories(dir);
  {
    std::ofstream exp(dir / "exp.pbtxt");
    exp << "env: \"mapping\"\nlevel: \"H3\"\nseed: " << seed
        << "\nbudget: 2500\nmethod { name: \"dcada\" }\n";
  }
  std::ofstream plan(dir / "plan.pbtxt");
  plan << "experiment: \"exp.pbtxt\"\n"
       << "domain: " << domain << "\n"
       << "transport: \"loopback\"\n"
       << "host { name: \"sim-host\" role: \"sim_server\" role: \"coordinator\" }\n"
       << "host { name: \"robot-host\" role: \"robot0\" role: \"robot1\" role: \"robot2\" "
          "role: \"robot3\" }\n";
  return dir / "plan.pbtxt";
}

std::vector<std::string> HostLaunch(const fs::path& plan, const std::string& host,
                                    const fs::path& out) {
  return Dcada({"launch", "--plan", plan.string(), "--host", host, "--out", out.string(),
                "--security", "off"});
}

TEST(PlanTest, TwoLaunchersRunTheInProcessEpisodes) {
  const TempDir tmp;
  const std::uint32_t domain = TestDomain(41);
  const fs::path plan_a = WriteHost(tmp.path() / "a", domain, 3);
  const fs::path plan_b = WriteHost(tmp.path() / "b", domain, 3);
  Child a(HostLaunch(plan_a, "sim-host", tmp.path() / "a" / "run"), tmp.path() / "a.log");
  Child b(HostLaunch(plan_b, "robot-host", tmp.path() / "b" / "run"), tmp.path() / "b.log");
  ASSERT_EQ(a.Wait(), 0) << a.log() << b.log();
  ASSERT_EQ(b.Wait(), 0) << b.log();
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());

  Child local(Dcada({"run", "--config", (tmp.path() / "a" / "exp.pbtxt").string(), "--out",
                     (tmp.path() / "local").string()}),
              tmp.path() / "local.log");
  ASSERT_EQ(local.Wait(), 0) << local.log();
  const std::string episodes = ReadFile(tmp.path() / "a" / "run" / "episodes.jsonl");
  EXPECT_FALSE(episodes.empty());
  EXPECT_EQ(episodes, ReadFile(tmp.path() / "local" / "episodes.jsonl"));

  // the coordinator's host has the results; the robots' host has its own processes only
  EXPECT_TRUE(fs::exists(tmp.path() / "a" / "run" / "summary.json"));
  EXPECT_FALSE(fs::exists(tmp.path() / "b" / "run" / "summary.json"));
  const auto processes =
      nlohmann::json::parse(ReadFile(tmp.path() / "b" / "run" / "processes.json"));
  ASSERT_EQ(processes["processes"].size(), 4U);
  EXPECT_EQ(processes["processes"][0]["name"], "robot0");
  const auto robot =
      nlohmann::json::parse(ReadFile(tmp.path() / "b" / "run" / "proc" / "robot2.json"));
  EXPECT_EQ(robot["host"], "robot-host");
  const auto sim =
      nlohmann::json::parse(ReadFile(tmp.path() / "a" / "run" / "proc" / "sim_server.json"));
  EXPECT_EQ(sim["host"], "sim-host");
  EXPECT_EQ(robot["experiment_sha256"], sim["experiment_sha256"]);
  EXPECT_EQ(robot["experiment_sha256"].get<std::string>().size(), 64U);
  // the coordinator's host has every process's own report, the other host's included
  const auto team = nlohmann::json::parse(ReadFile(tmp.path() / "a" / "run" / "team.json"));
  ASSERT_EQ(team["processes"].size(), 6U);
  for (const auto& p : team["processes"]) {
    const bool robot_host = p["name"].get<std::string>().rfind("robot", 0) == 0;
    EXPECT_EQ(p["host"], robot_host ? "robot-host" : "sim-host") << p.dump();
    EXPECT_EQ(p["experiment_sha256"], sim["experiment_sha256"]);
  }
  EXPECT_EQ(team["processes"][5]["name"], "robot3");
  EXPECT_EQ(team["processes"][5]["state"], "final");
  EXPECT_GT(team["processes"][5]["counters"]["actions"].get<std::uint64_t>(), 0U);
}

TEST(PlanTest, AHostWithAnotherExperimentIsRefusedByName) {
  const TempDir tmp;
  const std::uint32_t domain = TestDomain(43);
  const fs::path plan_a = WriteHost(tmp.path() / "a", domain, 3);
  const fs::path plan_b = WriteHost(tmp.path() / "b", domain, 4);  // another seed
  Child a(HostLaunch(plan_a, "sim-host", tmp.path() / "a" / "run"), tmp.path() / "a.log");
  Child b(HostLaunch(plan_b, "robot-host", tmp.path() / "b" / "run"), tmp.path() / "b.log");
  EXPECT_EQ(a.Wait(), 1) << a.log();
  EXPECT_EQ(b.Wait(), 1) << b.log();
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
  const std::string coordinator = ReadFile(tmp.path() / "a" / "run" / "logs" / "coordinator.log");
  EXPECT_NE(coordinator.find("on host 'robot-host' runs a different experiment"), std::string::npos)
      << coordinator;
  EXPECT_NE(coordinator.find("than the coordinator on host 'sim-host'"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp.path() / "a" / "run" / "summary.json"));
  // nothing ran: no episode was logged
  EXPECT_EQ(ReadFile(tmp.path() / "a" / "run" / "episodes.jsonl"), "");
}

// a user's Cyclone file, given as CYCLONEDDS_URI (taken without --transport) or as
// --transport FILE.xml: the processes use it and dcada adds only its discovery headroom
TEST(PlanTest, AUsersCycloneConfigIsHonoured) {
  const TempDir tmp;
  const fs::path xml = tmp.path() / "my-cyclone.xml";
  {
    std::ofstream out(xml);
    out << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
           "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><Peers>"
           "<Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>\n";
  }
  const std::vector<std::string> run = {"launch", "--env",      "mapping", "--level",
                                        "H3",     "--method",   "shared",  "--budget",
                                        "1500",   "--security", "off",     "--out"};
  std::vector<std::string> by_env = run;
  by_env.push_back((tmp.path() / "env").string());
  ASSERT_EQ(::setenv("CYCLONEDDS_URI", ("file://" + xml.string()).c_str(), 1), 0);
  Child env(Dcada(by_env), tmp.path() / "env.log");
  const int env_status = env.Wait();
  ::unsetenv("CYCLONEDDS_URI");
  ASSERT_EQ(env_status, 0) << env.log();
  EXPECT_NE(env.log().find("CYCLONEDDS_URI is set"), std::string::npos) << env.log();
  const std::string sim = ReadFile(tmp.path() / "env" / "logs" / "sim_server.log");
  EXPECT_NE(sim.find("from CYCLONEDDS_URI=file://" + xml.string() +
                     "; dcada adds: ParticipantIndex auto, MaxAutoParticipantIndex 15"),
            std::string::npos)
      << sim;
  EXPECT_NE(ReadFile(tmp.path() / "env" / "experiment.pbtxt").find("profile: \"env\""),
            std::string::npos);

  std::vector<std::string> by_file = run;
  by_file.insert(by_file.end(), {(tmp.path() / "file").string(), "--transport", xml.string()});
  Child file(Dcada(by_file), tmp.path() / "file.log");
  ASSERT_EQ(file.Wait(), 0) << file.log();
  EXPECT_NE(ReadFile(tmp.path() / "file" / "logs" / "robot3.log").find("from file " + xml.string()),
            std::string::npos);
  EXPECT_EQ(ReadFile(tmp.path() / "env" / "episodes.jsonl"),
            ReadFile(tmp.path() / "file" / "episodes.jsonl"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
