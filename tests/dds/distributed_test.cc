// The distributed runtime with real processes: dcada launch starts the simulator, four robot
// agents and the coordinator, each a Cyclone DDS participant on loopback in the run's own domain.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/config/transport.h"
#include "common/dds/dds_support.h"
#include "common/launch/supervisor.h"
#include "common/protocol/topics.h"
#include "tests/dds/process_test_util.h"

namespace dcada::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Json = nlohmann::json;
using test::Child;
using test::Dcada;
using test::ProcessesMentioning;
using test::ReadFile;
using test::RunFlags;
using test::TempDir;
using test::TestDomain;

// summary.json without the fields that measure time (and the command-dependent policy path)
Json Comparable(const fs::path& summary) {
  Json j = Json::parse(ReadFile(summary));
  j.erase("wall_seconds");
  j.erase("steps_per_second");
  return j;
}

TEST(Distributed, EveryMethodGivesTheInProcessResultsBitForBit) {
  TempDir tmp;
  for (const std::string method : {"dcada", "shared", "obs_norm", "random_perturb", "local_ft"}) {
    SCOPED_TRACE(method);
    const fs::path dist = tmp.path() / ("dist-" + method);
    const fs::path local = tmp.path() / ("local-" + method);
    std::vector<std::string> launch_args = RunFlags(method, "4000");
    launch_args.insert(launch_args.begin(), {"launch", "--out", dist.string()});
    Child launcher(Dcada(launch_args), tmp.path() / ("launch-" + method + ".log"));
    ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
    std::vector<std::string> run_args = RunFlags(method, "4000");
    run_args.insert(run_args.begin(), {"run", "--out", local.string()});
    Child run(Dcada(run_args), tmp.path() / ("run-" + method + ".log"));
    ASSERT_EQ(run.Wait(), 0) << run.log();

    const std::string episodes = ReadFile(local / "episodes.jsonl");
    ASSERT_FALSE(episodes.empty());
    EXPECT_EQ(ReadFile(dist / "episodes.jsonl"), episodes);  // every rollout, decision, index
    EXPECT_EQ(Comparable(dist / "summary.json"), Comparable(local / "summary.json"));
    const Json processes = Json::parse(ReadFile(dist / "processes.json"));
    EXPECT_EQ(processes["processes"].size(), 6U) << processes.dump();
  }
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

// the paper world preset over DDS: its checkpoint is loaded by every robot, its world by the
// simulator, and the results equal the in-process run's bit for bit
TEST(Distributed, ThePaperWorldGivesTheInProcessResultsBitForBit) {
  TempDir tmp;
  const fs::path dist = tmp.path() / "dist";
  const fs::path local = tmp.path() / "local";
  for (const std::string env : {"warehouse", "search_rescue"}) {
    SCOPED_TRACE(env);
    std::vector<std::string> flags = RunFlags("dcada", "4000");
    flags[1] = env;
    flags.insert(flags.end(), {"--world", "paper", "--overwrite"});
    std::vector<std::string> launch_args = flags;
    launch_args.insert(launch_args.begin(), {"launch", "--out", dist.string()});
    Child launcher(Dcada(launch_args), tmp.path() / ("launch-" + env + ".log"));
    ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
    std::vector<std::string> run_args = flags;
    run_args.insert(run_args.begin(), {"run", "--out", local.string()});
    Child run(Dcada(run_args), tmp.path() / ("run-" + env + ".log"));
    ASSERT_EQ(run.Wait(), 0) << run.log();
    const std::string episodes = ReadFile(local / "episodes.jsonl");
    ASSERT_FALSE(episodes.empty());
    EXPECT_EQ(ReadFile(dist / "episodes.jsonl"), episodes);
    const Json summary = Comparable(dist / "summary.json");
    EXPECT_EQ(summary, Comparable(local / "summary.json"));
    EXPECT_EQ(summary["world"], "paper");
    const std::string policy = summary["policy"];
    const std::string shipped = "checkpoints/paper/" + env + ".pb";
    ASSERT_GE(policy.size(), shipped.size()) << policy;
    EXPECT_EQ(policy.substr(policy.size() - shipped.size()), shipped) << policy;
  }
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

// the topics of the readers of each participant in the domain, from the built-in
// DCPSSubscription topic, seen by an observer participant of the test's own
std::map<std::string, std::set<std::string>> ReaderTopicsByParticipant(std::uint32_t domain,
                                                                       Child* launcher) {
  Participant observer(domain, config::TransportProfileXml("loopback"));
  const dds_entity_t reader =
      Check(dds_create_reader(observer.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
            "creating the DCPSSubscription reader");
  std::map<std::string, std::set<std::string>> topics;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  std::size_t dcada_readers = 0;
  // 6 processes: simulator 6 (rollout start, control, an action topic per robot), each robot 6,
  // coordinator 6 (reports, a status topic per other process) readers
  while (dcada_readers < 6 + 4 * 6 + 6 && std::chrono::steady_clock::now() < deadline &&
         launcher->running()) {
    void* samples[64] = {};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_read(reader, samples, infos, 64, 64);
    dcada_readers = 0;
    topics.clear();
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string topic = ep->topic_name;
      if (topic.rfind("dcada_", 0) != 0) continue;
      std::string key(reinterpret_cast<const char*>(ep->participant_key.v), 16);
      topics[key].insert(topic);
      ++dcada_readers;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(50ms);
  }
  return topics;
}

TEST(Distributed, RobotsGetOnlyTheirOwnObservationsAndTheCoordinatorNone) {
  TempDir tmp;
  const fs::path dist = tmp.path() / "run";
  const std::uint32_t domain = TestDomain(1);
  std::vector<std::string> args = RunFlags("dcada", "20000");
  // without DDS Security: the observer has no identity of the run (tests/security has the
  // secured runs)
  args.insert(args.begin(), {"launch", "--out", dist.string(), "--domain", std::to_string(domain),
                             "--share-domain", "--security", "off"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  const auto by_participant = ReaderTopicsByParticipant(domain, &launcher);

  // who is who: a robot has a reader on its own observation topic; the coordinator on reports
  std::map<int, std::set<std::string>> robots;
  std::set<std::string> coordinator;
  int coordinators = 0;
  for (const auto& [key, readers] : by_participant) {
    for (int r = 0; r < 4; ++r) {
      if (readers.count(protocol::ObservationTopic(r)) != 0) robots[r] = readers;
    }
    if (readers.count(protocol::kReportTopic) != 0) {
      coordinator = readers;
      ++coordinators;
    }
  }
  ASSERT_EQ(robots.size(), 4U) << launcher.log();
  ASSERT_EQ(coordinators, 1);
  for (const auto& [r, readers] : robots) {
    SCOPED_TRACE("robot " + std::to_string(r));
    for (int other = 0; other < 4; ++other) {
      // not even a reader on another robot's topic: those samples are never sent to it
      EXPECT_EQ(readers.count(protocol::ObservationTopic(other)), other == r ? 1U : 0U);
    }
    for (int other = 0; other < 4; ++other) {
      EXPECT_EQ(readers.count(protocol::ActionTopic(other)), 0U);
    }
    const std::set<std::string> expected{protocol::ObservationTopic(r), protocol::kAnnounceTopic,
                                         protocol::kReturnTopic,        protocol::kDecisionTopic,
                                         protocol::kEventTopic,         protocol::kControlTopic};
    EXPECT_EQ(readers, expected);
  }
  // the coordinator reads reports and process statuses: no world-channel topic at all
  std::set<std::string> expected_coordinator{protocol::kReportTopic,
                                             protocol::StatusTopic(protocol::kSimProcess)};
  for (int r = 0; r < 4; ++r) {
    expected_coordinator.insert(protocol::StatusTopic(protocol::RobotProcess(r)));
  }
  EXPECT_EQ(coordinator, expected_coordinator);

  ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
  // and what each process counted: one observation message per batch step (carrying every
  // live world's row), all of them its own
  const auto steps =
      Json::parse(ReadFile(dist / "summary.json"))["steps_used"].get<std::uint64_t>();
  EXPECT_EQ(steps, 20000U);
  const Json sim = Json::parse(ReadFile(dist / "proc" / "sim_server.json"));
  EXPECT_EQ(sim["counters"]["steps"].get<std::uint64_t>(), steps);
  const auto lock_steps = sim["counters"]["lock_steps"].get<std::uint64_t>();
  EXPECT_LT(lock_steps, steps);  // rollouts ran side by side
  EXPECT_GT(lock_steps, steps / 16);
  for (int r = 0; r < 4; ++r) {
    const Json proc =
        Json::parse(ReadFile(dist / "proc" / ("robot" + std::to_string(r) + ".json")));
    EXPECT_EQ(proc["status"], "ok");
    EXPECT_EQ(proc["counters"]["observations"].get<std::uint64_t>(), lock_steps);
    EXPECT_EQ(proc["counters"]["foreign_observations"].get<std::uint64_t>(), 0U);
  }
  const Json coord = Json::parse(ReadFile(dist / "proc" / "coordinator.json"));
  EXPECT_EQ(coord["counters"]["observations"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(coord["counters"]["actions"].get<std::uint64_t>(), 0U);
  EXPECT_GT(coord["counters"]["received"].get<std::uint64_t>(), 0U);  // its reports
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

fs::path WriteConfig(const fs::path& dir, const std::string& text) {
  fs::path file = dir / "experiment.pbtxt";
  std::ofstream(file) << text;
  return file;
}

TEST(Distributed, ARobotThatNeverAppearsFailsTheRunWithinTheTimeout) {
  TempDir tmp;
  const fs::path config = WriteConfig(tmp.path(), "transport { discovery_timeout_s: 3 }\n");
  std::vector<std::string> args = RunFlags("dcada", "4000");
  args.insert(args.begin(), {"launch", "--out", (tmp.path() / "run").string(), "--config",
                             config.string(), "--omit-robot", "3"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(launcher.Wait(60s), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 30s);
  const std::string log = launcher.log();
  EXPECT_NE(log.find("robot 3"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(tmp.path() / "run" / "summary.json"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

TEST(Distributed, ARobotThatDiesWithoutRestartsFailsTheRunAndNothingIsLeft) {
  // (with restarts, the default, the run goes on: tests/dds/restart_test.cc)
  TempDir tmp;
  const fs::path run = tmp.path() / "run";
  const fs::path config =
      WriteConfig(tmp.path(), "transport { robot_timeout_s: 2 restarts_per_process: 0 }\n");
  std::vector<std::string> args = RunFlags("dcada", "10000000");
  args.insert(args.begin(), {"launch", "--out", run.string(), "--config", config.string()});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  // wait until the run is under way, then kill robot 1 the hard way
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (ReadFile(run / "logs" / "coordinator.log").find("starting the run") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline && launcher.running()) {
    std::this_thread::sleep_for(20ms);
  }
  std::vector<pid_t> victims = ProcessesMentioning("--robot 1");
  pid_t victim = -1;
  for (pid_t p : victims) {
    if (ReadFile("/proc/" + std::to_string(p) + "/cmdline").find(run.string()) != std::string::npos)
      victim = p;
  }
  ASSERT_GT(victim, 0) << launcher.log();
  ASSERT_EQ(::kill(victim, SIGKILL), 0);
  const auto killed_at = std::chrono::steady_clock::now();
  EXPECT_EQ(launcher.Wait(60s), 1);
  EXPECT_LT(std::chrono::steady_clock::now() - killed_at, 20s);
  const std::string log = launcher.log();
  EXPECT_NE(log.find("robot1"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
