// Hung processes (docs/DISTRIBUTED.md §Failures): a process stopped with SIGSTOP loses its DDS
// liveliness; the coordinator names it at once and fails the run if it stays lost beyond
// hang_timeout_s, while one that is merely slow (back within it) does not change the results.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/dds/process_test_util.h"

namespace dcada::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using test::Child;
using test::Dcada;
using test::ProcessesMentioning;
using test::ReadFile;
using test::RunFlags;
using test::TempDir;
using test::WhenRunning;

TEST(Fault, ARobotStoppedForFiveSecondsIsNamedAndTheRunEndsAsUndisturbed) {
  TempDir tmp;
  const std::vector<std::string> flags = RunFlags("dcada", "150000");
  std::vector<std::string> run_args = flags;
  run_args.insert(run_args.begin(), {"run", "--out", (tmp.path() / "local").string()});
  Child local(Dcada(run_args), tmp.path() / "run.log");
  ASSERT_EQ(local.Wait(), 0) << local.log();

  const fs::path run = tmp.path() / "dist";
  std::vector<std::string> args = flags;
  args.insert(args.begin(), {"launch", "--out", run.string()});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  const pid_t robot = WhenRunning(run, "--robot 2", &launcher);
  ASSERT_GT(robot, 0) << launcher.log();
  ASSERT_EQ(::kill(robot, SIGSTOP), 0);
  std::this_thread::sleep_for(5s);
  ASSERT_EQ(::kill(robot, SIGCONT), 0);
  ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
  EXPECT_EQ(ReadFile(run / "episodes.jsonl"), ReadFile(tmp.path() / "local" / "episodes.jsonl"));
  // the coordinator noticed, named it, and saw it come back
  const std::string log = ReadFile(run / "logs" / "coordinator.log");
  EXPECT_NE(log.find("robot 2 shows no sign of life"), std::string::npos) << log;
  EXPECT_NE(log.find("robot 2 is back after"), std::string::npos) << log;
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

TEST(Fault, ASimulatorStoppedBeyondTheHangTimeoutFailsTheRunNamingIt) {
  TempDir tmp;
  const fs::path config = tmp.path() / "short_lease.pbtxt";
  std::ofstream(config) << "transport { liveliness_lease_s: 0.5 hang_timeout_s: 0.5 }\n";
  const fs::path run = tmp.path() / "dist";
  std::vector<std::string> args = RunFlags("dcada", "10000000");
  args.insert(args.begin(),
              {"launch", "--out", run.string(), "--config", config.string(), "--timeout", "120"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  const pid_t sim = WhenRunning(run, "dcada_sim_server", &launcher);
  ASSERT_GT(sim, 0) << launcher.log();
  ASSERT_EQ(::kill(sim, SIGSTOP), 0);
  const auto stopped = Clock::now();
  const fs::path coordinator_log = run / "logs" / "coordinator.log";
  const std::string named = "simulator stopped: no sign of life";
  while (ReadFile(coordinator_log).find(named) == std::string::npos &&
         Clock::now() < stopped + 10s) {
    std::this_thread::sleep_for(10ms);
  }
  const auto detected = Clock::now() - stopped;
  ::kill(sim, SIGCONT);  // (the launcher stops it in any case)
  EXPECT_EQ(launcher.Wait(), 1);
  EXPECT_LT(detected, 2s) << ReadFile(coordinator_log);
  const std::string log = launcher.log();
  EXPECT_NE(log.find("simulator stopped: no sign of life"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
