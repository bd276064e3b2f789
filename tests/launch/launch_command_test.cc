// `dcada launch` as a user runs it, with /bin/sh stand-ins for the three DDS executables
#include <gtest/gtest.h>
#include <signal.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/config/experiment.h"
#include "common/launch/domain.h"
#include "common/launch/supervisor.h"
#include "tests/config/temp_dir.h"
#include "tests/launch/child_test_util.h"

namespace dcada::launch {
namespace {

namespace fs = std::filesystem;
using config::test::TempDir;
using namespace std::chrono_literals;
using test::ReadFile;

constexpr const char* kProcessNames[] = {"sim_server", "robot0", "robot1",
                                         "robot2",     "robot3", "coordinator"};

// every stand-in: finds --run-dir and --robot, records its arguments and pid, then runs body
std::string StandIn(const std::string& base, const std::string& body) {
  return "run=; robot=; prev=\n"
         "for a in \"$@\"; do\n"
         "  case \"$prev\" in --run-dir) run=$a;; --robot) robot=$a;; esac\n"
         "  prev=$a\n"
         "done\n"
         "name=" +
         base +
         "$robot\n"
         "echo \"$@\" > \"$run/args.$name\"\n"
         "echo $$ > \"$run/pid.tmp.$name\"; mv \"$run/pid.tmp.$name\" \"$run/pid.$name\"\n" +
         body;
}

constexpr const char* kCounters =
    "echo \"{\\\"name\\\": \\\"$name\\\", \\\"samples\\\": 7}\" > \"$run/proc/$name.json\"\n";
constexpr const char* kSummary =
    "echo '{\"env\": \"mapping\", \"steps_used\": 42}' > \"$run/summary.json\"\n";

struct Result {
  int status = -1;
  std::string output;  // stdout and stderr
};

class LaunchCommandTest : public ::testing::Test {
 protected:
  // the three executables as scripts; robot_body runs in every robot
  void WriteStandIns(const std::string& sim_body, const std::string& robot_body,
                     const std::string& coordinator_body) {
    fs::create_directories(bin_);
    test::WriteScript(bin_ / "dcada_sim_server", StandIn("sim_server", sim_body));
    test::WriteScript(bin_ / "dcada_robot_agent", StandIn("robot", robot_body));
    test::WriteScript(bin_ / "dcada_coordinator", StandIn("coordinator", coordinator_body));
  }
  void WriteSuccessfulStandIns() {
    const std::string ok = std::string(kCounters) + "exit 0";
    WriteStandIns(ok, ok, std::string(kSummary) + kCounters + "exit 0");
  }
  std::vector<std::string> Args(std::vector<std::string> extra) const {
    std::vector<std::string> args{std::string(DCADA_BINARY_DIR) + "/dcada",
                                  "launch",
                                  "--out",
                                  run_.string(),
                                  "--bin-dir",
                                  bin_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
  // starts `argv` (the launcher) in a supervisor of the test's own
  std::size_t Spawn(const std::vector<std::string>& argv) {
    return launcher_.Start({"dcada", argv, tmp_.path() / "launcher.log"});
  }
  Result Wait(std::size_t i) {
    const auto deadline = std::chrono::steady_clock::now() + 120s;
    while (launcher_.result(i).running() && std::chrono::steady_clock::now() < deadline) {
      launcher_.Poll();
      std::this_thread::sleep_for(20ms);
    }
    EXPECT_FALSE(launcher_.result(i).running()) << "the launcher did not finish";
    launcher_.StopAll(kStopGrace, kPollInterval);
    const ChildResult& r = launcher_.result(i);
    return {r.state == ChildState::kExited ? r.exit_code : -1,
            ReadFile(tmp_.path() / "launcher.log")};
  }
  Result Launch(const std::vector<std::string>& extra) { return Wait(Spawn(Args(extra))); }

  // the pids the stand-ins recorded
  std::vector<pid_t> StandInPids() const {
    std::vector<pid_t> pids;
    for (const char* name : kProcessNames) {
      const fs::path file = run_ / (std::string("pid.") + name);
      if (fs::exists(file)) pids.push_back(std::stoi(ReadFile(file)));
    }
    return pids;
  }
  void ExpectNothingLeft() const {
    for (const pid_t pid : StandInPids()) EXPECT_TRUE(test::Gone(pid)) << "pid " << pid;
  }
  nlohmann::json Processes() const {
    return nlohmann::json::parse(ReadFile(run_ / "processes.json"));
  }

  TempDir tmp_;
  fs::path bin_ = tmp_.path() / "bin";
  fs::path run_ = tmp_.path() / "run";
  Supervisor launcher_;
};

// the line of stdout: the only line that is a JSON object
nlohmann::json SummaryLine(const std::string& output) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '{') return nlohmann::json::parse(line);
  }
  return nullptr;
}

TEST_F(LaunchCommandTest, SuccessWritesTheRunDirectory) {
  WriteSuccessfulStandIns();
  fs::create_directories(run_);
  test::WriteScript(run_ / "episodes.jsonl", "stale");  // an earlier run's results go first
  const std::vector<std::string> flags{
      "--env",       "warehouse", "--level", "H1",          "--method",
      "dcada",       "--seed",    "5",       "--budget",    "1000",
      "--transport", "lossy_5",   "--qos",   "sensor_data", "--action-timeout-ms",
      "20",          "--domain",  "217",     "--overwrite"};
  const Result r = Launch(flags);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(SummaryLine(r.output), nlohmann::json::parse(R"({"env":"mapping","steps_used":42})"));
  EXPECT_FALSE(fs::exists(run_ / "episodes.jsonl"));

  // the contract: each process's arguments
  const std::string run = fs::absolute(run_).string();
  // (DDS Security by default: a fresh PKI of the run's)
  const std::string common = "--config " + run + "/experiment.pbtxt --domain 217 --run-dir " + run +
                             " --security-dir " + run + "/security";
  EXPECT_EQ(ReadFile(run_ / "args.sim_server"), common + "\n");
  EXPECT_EQ(ReadFile(run_ / "args.robot2"), common + " --robot 2\n");
  EXPECT_EQ(ReadFile(run_ / "args.coordinator"), common + "\n");

  // processes.json: six entries with exit status, rusage, log and the process's counters
  const nlohmann::json p = Processes();
  EXPECT_EQ(p["outcome"], "success");
  EXPECT_EQ(p["domain"], 217);
  EXPECT_EQ(p["security"], "sign");
  EXPECT_TRUE(fs::exists(run_ / "security" / "robot2" / "key.pem"));
  ASSERT_EQ(p["processes"].size(), 6U);
  for (std::size_t i = 0; i < 6; ++i) {
    const nlohmann::json& e = p["processes"][i];
    EXPECT_EQ(e["name"], kProcessNames[i]);
    EXPECT_EQ(e["exit_status"], 0);
    EXPECT_TRUE(e["signal"].is_null());
    EXPECT_GE(e["user_cpu_s"].get<double>(), 0.0);
    EXPECT_GE(e["system_cpu_s"].get<double>(), 0.0);
    EXPECT_GT(e["max_rss_mib"].get<double>(), 0.0);
    EXPECT_EQ(e["log"], std::string("logs/") + kProcessNames[i] + ".log");
    EXPECT_TRUE(fs::exists(run_ / e["log"].get<std::string>()));
    EXPECT_EQ(e["proc"]["name"], kProcessNames[i]);
    EXPECT_EQ(e["proc"]["samples"], 7);
  }

  // experiment.pbtxt: the resolved experiment, read back equal
  config::Overrides o;
  o.env = "warehouse";
  o.level = "H1";
  o.method = "dcada";
  o.seed = 5;
  o.budget = 1000;
  o.transport = "lossy_5";
  o.world_qos = "sensor_data";
  o.action_timeout_ms = 20;
  const config::Experiment expected = config::LoadExperiment(std::nullopt, o);
  EXPECT_EQ(config::LoadExperiment(run_ / "experiment.pbtxt"), expected);
  EXPECT_EQ(expected.transport.profile, "lossy_5");
  EXPECT_EQ(expected.transport.world.name, "sensor_data");
  EXPECT_NE(r.output.find("coordinator"), std::string::npos);  // the process table
  ExpectNothingLeft();
}

TEST_F(LaunchCommandTest, AFailingRobotStopsEverythingAndIsNamed) {
  const std::string wait = "exec sleep 1000";
  WriteStandIns(wait,
                // robot 2 fails once all six are up
                "if [ \"$robot\" = 2 ]; then\n"
                "  while [ $(ls \"$run\" | grep -c '^pid\\.[rsc]') -lt 6 ]; do sleep 0.02; done\n"
                "  echo 'error: robot 2: no observation for 10 s' >&2; exit 1\n"
                "fi\n" +
                    wait,
                wait);
  const Result r = Launch({});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("robot2 (pid "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exited with status 1: error: robot 2: no observation for 10 s"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(StandInPids().size(), 6U);
  ExpectNothingLeft();
  const nlohmann::json p = Processes();
  EXPECT_EQ(p["outcome"], "child_failed");
  ASSERT_EQ(p["processes"].size(), 6U);
  EXPECT_EQ(p["processes"][3]["exit_status"], 1);
  EXPECT_EQ(p["processes"][3]["stopped_by_launcher"], false);
  EXPECT_EQ(p["processes"][0]["signal"], "SIGTERM");
  EXPECT_EQ(p["processes"][0]["stopped_by_launcher"], true);
  EXPECT_FALSE(fs::exists(run_ / "summary.json"));
  EXPECT_TRUE(SummaryLine(r.output).is_null());
}

TEST_F(LaunchCommandTest, OmitRobotStartsFive) {
  WriteSuccessfulStandIns();
  const Result r = Launch({"--omit-robot", "1"});
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json p = Processes();
  ASSERT_EQ(p["processes"].size(), 5U);
  for (const auto& e : p["processes"]) EXPECT_NE(e["name"], "robot1");
  EXPECT_FALSE(fs::exists(run_ / "args.robot1"));
  EXPECT_TRUE(fs::exists(run_ / "args.robot3"));
  // a domain was chosen and named
  EXPECT_GE(p["domain"].get<int>(), launch::kAutoDomainLow);
  EXPECT_LE(p["domain"].get<int>(), launch::kAutoDomainHigh);
  EXPECT_NE(r.output.find("DDS domain " + std::to_string(p["domain"].get<int>())),
            std::string::npos);
}

TEST_F(LaunchCommandTest, SigintStopsEverything) {
  const std::string wait = "exec sleep 1000";
  WriteStandIns(wait, wait, wait);
  const std::size_t i = Spawn(Args({}));
  for (const char* name : kProcessNames) {
    ASSERT_TRUE(test::WaitForFile(run_ / (std::string("pid.") + name), 30s)) << name;
  }
  ::kill(launcher_.result(i).pid, SIGINT);
  const Result r = Wait(i);
  EXPECT_EQ(r.status, 128 + SIGINT) << r.output;
  EXPECT_NE(r.output.find("interrupted by SIGINT"), std::string::npos) << r.output;
  EXPECT_EQ(Processes()["outcome"], "interrupted");
  ExpectNothingLeft();
}

TEST_F(LaunchCommandTest, CoordinatorSuccessWithoutSummaryIsAFailure) {
  WriteStandIns("exit 0", "exit 0", "exit 0");
  const Result r = Launch({"--timeout", "60"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("summary.json is missing"), std::string::npos) << r.output;
}

TEST_F(LaunchCommandTest, ErrorsBeforeAnythingStarts) {
  WriteSuccessfulStandIns();
  Result r = Launch({"--level", "H7"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--level: unknown value 'H7'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(run_ / "logs"));
  fs::remove(bin_ / "dcada_coordinator");
  r = Launch({});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dcada_coordinator: not found"), std::string::npos) << r.output;
  EXPECT_TRUE(StandInPids().empty());
}

void WriteText(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// every file under dir (relative path -> content)
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? ReadFile(e.path()) : "/";
  }
  return files;
}

TEST_F(LaunchCommandTest, AnEarlierRunIsRefusedUnlessOverwritten) {
  WriteSuccessfulStandIns();
  fs::create_directories(run_ / "logs");
  WriteText(run_ / "wire.json", "{}");
  WriteText(run_ / "capture.pcap", "old capture");
  WriteText(run_ / "logs" / "robot0.log", "old log");
  WriteText(run_ / "notes.txt", "the user's own file");
  const auto before = Snapshot(run_);
  Result r = Launch({});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dcada: error: --out " + run_.string() +
                          ": holds the results of an earlier run (logs/, capture.pcap, "
                          "wire.json); pass --overwrite to remove them and run again there, or "
                          "choose another --out\n"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(Snapshot(run_), before);  // nothing written or removed
  EXPECT_TRUE(StandInPids().empty());

  r = Launch({"--overwrite"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(run_ / "wire.json"));
  EXPECT_FALSE(fs::exists(run_ / "capture.pcap"));
  EXPECT_EQ(ReadFile(run_ / "logs" / "robot0.log"), "");  // this run's (empty) log
  EXPECT_EQ(ReadFile(run_ / "notes.txt"), "the user's own file");
  EXPECT_EQ(Processes()["outcome"], "success");
}

TEST_F(LaunchCommandTest, ASecondLaunchIntoTheSameDirectoryFailsAtOnce) {
  // the first run's coordinator waits for a file of the test's before it finishes
  const fs::path go = tmp_.path() / "go";
  const std::string ok = std::string(kCounters) + "exit 0";
  WriteStandIns(ok, ok,
                "while [ ! -e '" + go.string() + "' ]; do sleep 0.02; done\n" + kSummary +
                    kCounters + "exit 0");
  const std::size_t first = Spawn(Args({}));
  ASSERT_TRUE(test::WaitForFile(run_ / "pid.coordinator", 30s));
  const pid_t holder = launcher_.result(first).pid;

  Supervisor second_sup;
  const std::size_t second =
      second_sup.Start({"second", Args({"--overwrite"}), tmp_.path() / "second.log"});
  while (second_sup.result(second).running()) {
    second_sup.Poll();
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(second_sup.result(second).exit_code, 2);
  const std::string out = ReadFile(tmp_.path() / "second.log");
  EXPECT_NE(out.find("dcada: error: --out " + run_.string() +
                     ": the run directory is in use by process " + std::to_string(holder) +
                     " (it holds " + (run_ / ".lock").string() +
                     "); wait for that run to end or choose another --out\n"),
            std::string::npos)
      << out;

  // the first run is unaffected: its logs are still there and it finishes
  EXPECT_TRUE(fs::exists(run_ / "logs" / "coordinator.log"));
  WriteText(go, "");
  const Result r = Wait(first);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(Processes()["outcome"], "success");
  ExpectNothingLeft();
}

TEST_F(LaunchCommandTest, AGivenDomainInUseIsAnError) {
  WriteSuccessfulStandIns();
  constexpr int kDomain = 219;
  std::optional<DomainLock> lock = DomainLock::TryAcquire(DefaultLockDir(), kDomain);
  ASSERT_TRUE(lock.has_value() && lock->held()) << "domain " << kDomain << " is locked elsewhere";
  const Result r = Launch({"--domain", std::to_string(kDomain)});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dcada: error: --domain 219: DDS domain 219 is in use by another dcada "
                          "launch (pid " +
                          std::to_string(::getpid()) + ", holding " +
                          DomainLockFile(DefaultLockDir(), kDomain).string() +
                          "); omit --domain to have a free one chosen\n"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(StandInPids().empty());
  EXPECT_FALSE(fs::exists(run_));
  lock.reset();
  const Result ok = Launch({"--domain", std::to_string(kDomain)});
  EXPECT_EQ(ok.status, 0) << ok.output;
}

TEST(LaunchScriptTest, FindsTheBuildOrSaysItIsNotBuilt) {
  TempDir tmp;
  const std::string script = std::string(DCADA_SOURCE_DIR) + "/deploy/dcada-launch";
  Supervisor sup;
  const auto run = [&](const std::string& build_dir, const std::string& log) {
    const std::size_t i =
        sup.Start({"script",
                   {"/usr/bin/env", "DCADA_BUILD_DIR=" + build_dir, script, "--help"},
                   tmp.path() / log});
    while (sup.result(i).running()) {
      sup.Poll();
      std::this_thread::sleep_for(20ms);
    }
    return sup.result(i);
  };
  const ChildResult missing = run((tmp.path() / "nowhere").string(), "missing.log");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(ReadFile(tmp.path() / "missing.log").find("not built"), std::string::npos);
  const ChildResult help = run(DCADA_BINARY_DIR, "help.log");
  EXPECT_EQ(help.exit_code, 0) << ReadFile(tmp.path() / "help.log");
  EXPECT_NE(ReadFile(tmp.path() / "help.log").find("--omit-robot"), std::string::npos);
}

}  // namespace
}  // namespace dcada::launch
