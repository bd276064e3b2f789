// A SIGTERM to any process of a distributed run (real processes, loopback, the test's own
// domain): the process publishes a failed ProcessStatus, writes proc/<name>.json, the launcher
// names it in its error, and no process of the run is left.
#include <gtest/gtest.h>
#include <signal.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/config/transport.h"
#include "common/dds/dds_support.h"
#include "common/dds/node_runner.h"
#include "common/dds/sample_reader.h"
#include "common/protocol/topics.h"
#include "dcada.h"
#include "tests/dds/process_test_util.h"

namespace dcada::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using test::Child;
using test::CommandLine;
using test::Dcada;
using test::ProcessesMentioning;
using test::ReadFile;
using test::RunFlags;
using test::TempDir;
using test::TestDomain;
using Json = nlohmann::json;
using Clock = NodeRunner::Clock;

struct Victim {
  const char* name;    ///< the launcher's name of the process (proc/<name>.json, its log)
  const char* marker;  ///< what only its command line holds
  std::uint8_t role;   ///< its ProcessStatus key
  std::int32_t robot;
};

class StopTest : public ::testing::TestWithParam<Victim> {};

TEST_P(StopTest, ASigtermedProcessReportsItsFailureAndTheLauncherNamesIt) {
  const Victim& victim = GetParam();
  TempDir tmp;
  const fs::path run = tmp.path() / "run";
  const std::uint32_t domain = TestDomain(10 + victim.role * 4 + victim.robot);

  // an observer of every process's status, there before the run's processes
  Participant observer(domain, config::TransportProfileXml("loopback"));
  const QosPtr qos = ControlQos();
  std::vector<dcada_dds_ProcessStatus> statuses;
  SampleReader reader(
      observer.get(),
      MakeTopic(observer.get(), &dcada_dds_ProcessStatus_desc, protocol::StatusTopic(victim.name)),
      &dcada_dds_ProcessStatus_desc, qos.get(),
      [&](const void* s) { statuses.push_back(*static_cast<const dcada_dds_ProcessStatus*>(s)); });
  NodeRunner runner(observer.get());
  runner.Add(&reader);

  std::vector<std::string> args = RunFlags("dcada", "10000000");
  // without DDS Security: the observer has no identity of the run
  args.insert(args.begin(), {"launch", "--out", run.string(), "--domain", std::to_string(domain),
                             "--share-domain", "--security", "off"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  const auto started = Clock::now() + 60s;
  while (ReadFile(run / "logs" / "coordinator.log").find("starting the run") == std::string::npos &&
         Clock::now() < started && launcher.running()) {
    runner.Wait(Clock::now() + 20ms);
  }
  pid_t pid = -1;
  for (const pid_t p : ProcessesMentioning(run.string())) {
    if (CommandLine(p).find(victim.marker) != std::string::npos) pid = p;
  }
  ASSERT_GT(pid, 0) << launcher.log();
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const auto stopped_at = Clock::now();
  while (launcher.running() && Clock::now() < stopped_at + 30s) runner.Wait(Clock::now() + 20ms);
  runner.Wait(Clock::now() + 200ms);  // the last samples
  EXPECT_EQ(launcher.Wait(30s), 1);
  EXPECT_LT(Clock::now() - stopped_at, 20s);

  // the launcher names the process and why it ended
  const std::string log = launcher.log();
  const std::string named = std::string(victim.name) + " (pid " + std::to_string(pid) + ")";
  EXPECT_NE(log.find(named + " exited with status 1"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped by SIGTERM"), std::string::npos) << log;
  // its own file says so
  const fs::path proc_file = run / "proc" / (std::string(victim.name) + ".json");
  ASSERT_TRUE(fs::exists(proc_file)) << log;
  const Json proc = Json::parse(ReadFile(proc_file));
  EXPECT_EQ(proc["status"], "failed");
  EXPECT_EQ(proc["pid"].get<pid_t>(), pid);
  EXPECT_NE(proc["error"].get<std::string>().find("stopped by SIGTERM"), std::string::npos)
      << proc.dump();
  // and it told the others: its last status is "failed"
  std::vector<std::uint8_t> states;
  for (const auto& s : statuses) {
    if (s.role == victim.role && s.robot == victim.robot) states.push_back(s.state);
  }
  ASSERT_FALSE(states.empty()) << "no status of " << victim.name;
  EXPECT_EQ(states.back(), 2) << victim.name;  // failed
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

std::string VictimName(const ::testing::TestParamInfo<Victim>& param) { return param.param.name; }
INSTANTIATE_TEST_SUITE_P(EveryRole, StopTest,
                         ::testing::Values(Victim{"sim_server", "dcada_sim_server", 0, -1},
                                           Victim{"robot2", "--robot 2", 1, 2},
                                           Victim{"coordinator", "dcada_coordinator", 2, -1}),
                         VictimName);

}  // namespace
}  // namespace dcada::dds
