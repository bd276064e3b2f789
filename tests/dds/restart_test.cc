// Runs that survive faults (docs/FAULTS.md): kill -9 of the simulator, a robot or the
// coordinator at a random point (seeded: after a random number of the run's rollouts have been
// reported, whatever the machine's speed) of a distributed run makes the launcher restart the
// team from the newest checkpoint, and the run ends with the episodes and summary of an
// undisturbed run; SIGKILL of the launcher itself is continued with `launch --resume`.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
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
using test::TempDir;
using test::WhenRunning;

constexpr const char* kBudget = "60000";

// the run's flags, with a checkpoint every 10 nominal episodes (several in a 60,000-step run)
std::vector<std::string> RunFlags(const std::string& method, const std::string& budget) {
  std::vector<std::string> flags = test::RunFlags(method, budget);
  flags.insert(flags.end(), {"--checkpoint-episodes", "10"});
  return flags;
}

// the summary without its wall-clock fields
std::string Deterministic(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  j.erase("wall_seconds");
  j.erase("steps_per_second");
  return j.dump(1);
}

// the rollout reports in a run's journal (the coordinator appends one line per report)
std::size_t Reports(const fs::path& run) {
  std::ifstream in(run / "journal" / "reports.jsonl");
  return static_cast<std::size_t>(
      std::count(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>(), '\n'));
}

// waits until the run's journal holds `count` reports; false when the launcher ended first or
// a minute passed
bool WhenReported(const fs::path& run, std::size_t count, Child* launcher) {
  const auto deadline = Clock::now() + 60s;
  while (Reports(run) < count) {
    if (!launcher->running() || Clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

class RestartTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    reference_ = new TempDir;
    std::vector<std::string> args = RunFlags("dcada", kBudget);
    args.insert(args.begin(), {"run", "--out", (reference_->path() / "local").string()});
    Child local(Dcada(args), reference_->path() / "run.log");
    ASSERT_EQ(local.Wait(), 0) << local.log();
  }
  static void TearDownTestSuite() {
    delete reference_;
    reference_ = nullptr;
  }
  static fs::path Reference() { return reference_->path() / "local"; }
  // a seeded point of the run: after 10 % to 70 % of its rollouts have been reported
  static std::size_t KillPoint(unsigned seed) {
    std::mt19937 rng(seed);  // NOLINT(cert-msc51-cpp): a seeded kill point, reproducible
    const std::size_t total = Reports(Reference());
    return total / 10 + rng() % (total * 6 / 10);
  }

  // kill -9 of the process marked `marker` at a seeded random point of the run
  void KillOnceAndExpectIdentical(const std::string& marker, const std::string& name,
                                  unsigned seed) {
    TempDir tmp;
    const fs::path run = tmp.path() / "dist";
    std::vector<std::string> args = RunFlags("dcada", kBudget);
    args.insert(args.begin(), {"launch", "--out", run.string(), "--timeout", "200"});
    Child launcher(Dcada(args), tmp.path() / "launch.log");
    const std::size_t kill_after = KillPoint(seed);
    const pid_t victim = WhenRunning(run, marker, &launcher);
    ASSERT_GT(victim, 0) << launcher.log();
    ASSERT_TRUE(WhenReported(run, kill_after, &launcher))
        << "the run ended before " << kill_after << " reports: " << launcher.log();
    ASSERT_EQ(::kill(victim, SIGKILL), 0);
    const std::int64_t killed_ms = launch::UnixMillis();
    ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
    EXPECT_EQ(ReadFile(run / "episodes.jsonl"), ReadFile(Reference() / "episodes.jsonl"));
    EXPECT_EQ(Deterministic(run), Deterministic(Reference()));
    // the restart is on record: who, when, from which checkpoint, how much was redone
    std::istringstream lines(ReadFile(run / "restarts.jsonl"));
    std::string line;
    ASSERT_TRUE(std::getline(lines, line)) << launcher.log();
    const auto r = nlohmann::json::parse(line);
    EXPECT_EQ(r["process"], name);
    EXPECT_EQ(r["signal"], "SIGKILL");
    const std::int64_t detected_ms = r["detected_unix_ms"].get<std::int64_t>() - killed_ms;
    EXPECT_GE(detected_ms, 0);
    EXPECT_LT(detected_ms, 2000);
    EXPECT_FALSE(std::getline(lines, line)) << "one kill, one restart";
    std::printf(
        "[ fault    ] kill -9 %s after %zu of %zu rollout reports: detected in %lld ms, resumed "
        "from checkpoint %d, %d steps redone, identical\n",
        name.c_str(), kill_after, Reports(Reference()), static_cast<long long>(detected_ms),
        r["resumed_from_checkpoint"].get<int>(), r["steps_redone"].get<int>());
    EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
  }

 private:
  static TempDir* reference_;
};

TempDir* RestartTest::reference_ = nullptr;

TEST_F(RestartTest, ARobotKilledIsRestartedAndTheRunEndsIdentical) {
  KillOnceAndExpectIdentical("--robot 1", "robot1", 11);
}

TEST_F(RestartTest, TheSimulatorKilledIsRestartedAndTheRunEndsIdentical) {
  KillOnceAndExpectIdentical("dcada_sim_server", "sim_server", 12);
}

TEST_F(RestartTest, TheCoordinatorKilledIsRestartedAndTheRunEndsIdentical) {
  KillOnceAndExpectIdentical("dcada_coordinator", "coordinator", 13);
}

TEST_F(RestartTest, AKilledLauncherIsResumedAndTheRunEndsIdentical) {
  TempDir tmp;
  const fs::path run = tmp.path() / "dist";
  std::vector<std::string> args = RunFlags("dcada", kBudget);
  args.insert(args.begin(), {"launch", "--out", run.string(), "--timeout", "200"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  ASSERT_GT(WhenRunning(run, "dcada_coordinator", &launcher), 0) << launcher.log();
  const std::size_t kill_after = KillPoint(14);
  ASSERT_TRUE(WhenReported(run, kill_after, &launcher))
      << "the run ended before " << kill_after << " reports: " << launcher.log();
  ASSERT_EQ(::kill(launcher.pid(), SIGKILL), 0);
  EXPECT_EQ(launcher.Wait(), -1);
  // its processes die with it (PR_SET_PDEATHSIG); nothing is left running
  const auto deadline = Clock::now() + 10s;
  while (!ProcessesMentioning(run.string()).empty() && Clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_TRUE(ProcessesMentioning(run.string()).empty());
  EXPECT_FALSE(fs::exists(run / "summary.json"));
  // processes.json says the run was going when the launcher went
  const auto processes = nlohmann::json::parse(ReadFile(run / "processes.json"));
  EXPECT_EQ(processes["outcome"], "running");
  Child resumed(Dcada({"launch", "--resume", run.string(), "--timeout", "200"}),
                tmp.path() / "resume.log");
  ASSERT_EQ(resumed.Wait(), 0) << resumed.log();
  EXPECT_NE(resumed.log().find("resuming"), std::string::npos) << resumed.log();
  EXPECT_EQ(ReadFile(run / "episodes.jsonl"), ReadFile(Reference() / "episodes.jsonl"));
  EXPECT_EQ(Deterministic(run), Deterministic(Reference()));
  // a finished run resumes to nothing
  Child again(Dcada({"launch", "--resume", run.string()}), tmp.path() / "again.log");
  EXPECT_EQ(again.Wait(), 0) << again.log();
  EXPECT_NE(again.log().find("nothing to resume"), std::string::npos) << again.log();
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
