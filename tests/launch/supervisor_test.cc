// the supervisor with stand-in children: /bin/sh scripts that exit 0, exit 3, or never exit
#include "common/launch/supervisor.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <string>
#include <vector>

#include "common/launch/log_tail.h"
#include "common/launch/stop_signals.h"
#include "common/launch/supervise.h"
#include "tests/config/temp_dir.h"
#include "tests/launch/child_test_util.h"

namespace dcada::launch {
namespace {

using config::test::TempDir;
using namespace std::chrono_literals;
using test::Gone;
using test::WaitForFile;
using test::WriteScript;

constexpr const char* kExitZero = "echo started; exit 0";
constexpr const char* kExitThree =
    "sleep 0.2; echo 'error: robot 2: the world went away' >&2; exit 3";
constexpr const char* kSleeper = "exec sleep 1000";
// ignores SIGTERM (the disposition survives exec) and says when it does
constexpr const char* kStubborn = "trap '' TERM; touch \"$0.ready\"; exec sleep 1000";

class SupervisorTest : public ::testing::Test {
 protected:
  // a script child named `name` running `body`
  ChildSpec Spec(const std::string& name, const std::string& body) const {
    const auto script = WriteScript(tmp_.path() / name, body);
    return {name, {script.string()}, tmp_.path() / (name + ".log")};
  }
  std::size_t Start(const std::string& name, const std::string& body) {
    const std::size_t i = sup_->Start(Spec(name, body));
    pids_.push_back(sup_->result(i).pid);
    return i;
  }
  SupervisePolicy FastPolicy(std::size_t primary) const {
    SupervisePolicy p;
    p.primary = primary;
    p.stop_grace = 300ms;
    p.drain_timeout = 2000ms;
    p.timeout = 60'000ms;  // a broken supervisor fails the test instead of hanging it
    return p;
  }
  // two children, the second the primary, supervised to the end
  Outcome SimAndCoordinator(const std::string& sim, const std::string& coordinator,
                            const SupervisePolicy& policy) {
    Start("sim_server", sim);
    Start("coordinator", coordinator);
    return Supervise(sup_.get(), policy);
  }
  // after every test: no child is left, whether the test reaped it or the destructor did
  void TearDown() override {
    sup_.reset();
    for (const pid_t pid : pids_) EXPECT_TRUE(Gone(pid)) << "pid " << pid << " is still alive";
  }

  TempDir tmp_;
  std::unique_ptr<Supervisor> sup_ = std::make_unique<Supervisor>();
  std::vector<pid_t> pids_;
};

TEST_F(SupervisorTest, AllSucceedAndRusageIsFilled) {
  Start("a", kExitZero);
  Start("b", "i=0; while [ $i -lt 20000 ]; do i=$((i+1)); done; exit 0");  // some CPU time
  const Outcome outcome = Supervise(sup_.get(), FastPolicy(1));
  EXPECT_EQ(outcome.kind, Outcome::Kind::kSuccess);
  EXPECT_TRUE(outcome.children.empty());
  for (std::size_t i = 0; i < sup_->size(); ++i) {
    const ChildResult& r = sup_->result(i);
    EXPECT_TRUE(r.succeeded()) << r.name << " " << r.Describe();
    EXPECT_FALSE(r.stopped);
    EXPECT_GE(r.user_cpu_s, 0.0);
    EXPECT_GE(r.system_cpu_s, 0.0);
    EXPECT_GT(r.max_rss_mib, 0.0);
    EXPECT_GE(r.wall_s, 0.0);
  }
  EXPECT_GT(sup_->result(1).user_cpu_s + sup_->result(1).system_cpu_s, 0.0);
  EXPECT_EQ(test::ReadFile(tmp_.path() / "a.log"), "started\n");
  EXPECT_EQ(Explain(outcome, *sup_, FastPolicy(1)), "all 2 processes exited with status 0");
}

TEST_F(SupervisorTest, AFailingChildStopsTheOthersAndIsNamed) {
  Start("sim_server", kSleeper);
  Start("robot0", kExitZero);
  Start("robot2", kExitThree);
  Start("coordinator", kSleeper);
  const Outcome outcome = Supervise(sup_.get(), FastPolicy(3));
  ASSERT_EQ(outcome.kind, Outcome::Kind::kChildFailed);
  ASSERT_EQ(outcome.children, std::vector<std::size_t>{2});
  EXPECT_EQ(sup_->running(), 0U);
  EXPECT_EQ(sup_->result(2).state, ChildState::kExited);
  EXPECT_EQ(sup_->result(2).exit_code, 3);
  EXPECT_FALSE(sup_->result(2).stopped);
  for (const std::size_t i : {0U, 3U}) {
    const ChildResult& r = sup_->result(i);
    EXPECT_TRUE(r.stopped) << r.name;
    EXPECT_EQ(r.state, ChildState::kSignaled) << r.name;
    EXPECT_EQ(r.term_signal, SIGTERM) << r.name;
    EXPECT_FALSE(r.killed) << r.name;
  }
  EXPECT_TRUE(sup_->result(1).succeeded());
  const std::string text = Explain(outcome, *sup_, FastPolicy(3));
  EXPECT_NE(text.find("robot2 (pid "), std::string::npos) << text;
  EXPECT_NE(text.find("exited with status 3: error: robot 2: the world went away"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("robot2.log"), std::string::npos) << text;
  EXPECT_EQ(OutcomeName(outcome.kind), "child_failed");
}

// a node that fails tells the others, which fail too: the one that started it may exit after
// the first of them, and is named as well
TEST_F(SupervisorTest, ChildrenThatFailSoonAfterTheFirstAreNamedToo) {
  Start("sim_server", kSleeper);
  Start("robot1", "sleep 0.8; echo 'error: robot 1: stopped by SIGTERM'; exit 1");
  Start("coordinator", "echo 'error: robot 1 failed (see its log)'; exit 1");
  SupervisePolicy policy = FastPolicy(2);
  policy.failure_settle = 2500ms;
  const Outcome outcome = Supervise(sup_.get(), policy);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kChildFailed);
  EXPECT_EQ(outcome.children, (std::vector<std::size_t>{2, 1}));
  EXPECT_TRUE(sup_->result(0).stopped);
  EXPECT_FALSE(sup_->result(1).stopped);
  const std::string text = Explain(outcome, *sup_, policy);
  EXPECT_NE(text.find("robot1 (pid "), std::string::npos) << text;
  EXPECT_NE(text.find("stopped by SIGTERM"), std::string::npos) << text;
}

TEST_F(SupervisorTest, AFailureWaitsNoLongerThanTheSettleTime) {
  Start("sim_server", kSleeper);
  Start("robot2", kExitThree);
  SupervisePolicy policy = FastPolicy(0);
  policy.failure_settle = 200ms;
  const auto start = std::chrono::steady_clock::now();
  const Outcome outcome = Supervise(sup_.get(), policy);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kChildFailed);
  EXPECT_EQ(outcome.children, std::vector<std::size_t>{1});
  EXPECT_TRUE(sup_->result(0).stopped);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 200ms);
}

TEST_F(SupervisorTest, AChildKilledByASignalIsAFailure) {
  Start("sim_server", kSleeper);
  Start("robot1", "kill -SEGV $$");
  const Outcome outcome = Supervise(sup_.get(), FastPolicy(0));
  ASSERT_EQ(outcome.kind, Outcome::Kind::kChildFailed);
  ASSERT_EQ(outcome.children, std::vector<std::size_t>{1});
  EXPECT_EQ(sup_->result(1).term_signal, SIGSEGV);
  EXPECT_NE(Explain(outcome, *sup_, FastPolicy(0)).find("robot1 (pid "), std::string::npos);
  EXPECT_NE(sup_->result(1).Describe().find("killed by SIGSEGV"), std::string::npos);
}

TEST_F(SupervisorTest, AChildIgnoringSigtermIsKilled) {
  const std::size_t stubborn = Start("stubborn", kStubborn);
  Start("polite", kSleeper);
  ASSERT_TRUE(WaitForFile(tmp_.path() / "stubborn.ready", 10s));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::size_t> stopped = sup_->StopAll(300ms, 20ms);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 300ms);
  EXPECT_EQ(stopped.size(), 2U);
  const ChildResult& r = sup_->result(stubborn);
  EXPECT_TRUE(r.stopped);
  EXPECT_TRUE(r.killed);
  EXPECT_EQ(r.state, ChildState::kSignaled);
  EXPECT_EQ(r.term_signal, SIGKILL);
  EXPECT_EQ(r.Describe(), "killed by SIGKILL (sent by the launcher)");
  EXPECT_FALSE(sup_->result(1).killed);
  EXPECT_EQ(sup_->result(1).term_signal, SIGTERM);
  for (const pid_t pid : pids_) EXPECT_TRUE(Gone(pid));
}

TEST_F(SupervisorTest, AGrandchildGoesWithItsParent) {
  // the child starts a process of its own and then never exits
  Start("parent", "sleep 1000 & echo $! > \"$0.tmp\"; mv \"$0.tmp\" \"$0.child\"; exec sleep 1000");
  ASSERT_TRUE(WaitForFile(tmp_.path() / "parent.child", 10s));
  const pid_t grandchild = std::stoi(test::ReadFile(tmp_.path() / "parent.child"));
  sup_->StopAll(300ms, 20ms);
  EXPECT_TRUE(test::DeadWithin(grandchild, 5s));
}

TEST_F(SupervisorTest, PrimarySuccessWaitsForTheOthers) {
  const Outcome outcome = SimAndCoordinator("sleep 0.3; exit 0", kExitZero, FastPolicy(1));
  EXPECT_EQ(outcome.kind, Outcome::Kind::kSuccess);
  EXPECT_TRUE(sup_->result(0).succeeded());
}

TEST_F(SupervisorTest, LeftoversAfterThePrimaryAreStoppedAndAFailure) {
  SupervisePolicy policy = FastPolicy(1);
  policy.drain_timeout = 300ms;
  const Outcome outcome = SimAndCoordinator(kSleeper, kExitZero, policy);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kLeftover);
  EXPECT_EQ(outcome.children, std::vector<std::size_t>{0});
  EXPECT_TRUE(sup_->result(0).stopped);
  EXPECT_EQ(Explain(outcome, *sup_, policy),
            "coordinator finished, but sim_server had not exited 0.3 s later and had to be "
            "stopped");
}

TEST_F(SupervisorTest, TimeoutStopsEverything) {
  SupervisePolicy policy = FastPolicy(1);
  policy.timeout = 300ms;
  const Outcome outcome = SimAndCoordinator(kSleeper, kSleeper, policy);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kTimeout);
  EXPECT_EQ(outcome.children.size(), 2U);
  EXPECT_NE(Explain(outcome, *sup_, policy).find("--timeout 0.3 s"), std::string::npos);
}

TEST_F(SupervisorTest, AStopRequestStopsEverything) {
  SupervisePolicy policy = FastPolicy(1);
  int polls = 0;
  policy.stop_requested = [&] { return ++polls >= 5 ? SIGINT : 0; };
  const Outcome outcome = SimAndCoordinator(kSleeper, kSleeper, policy);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kInterrupted);
  EXPECT_EQ(outcome.signal, SIGINT);
  EXPECT_EQ(Explain(outcome, *sup_, policy),
            "interrupted by SIGINT; stopped sim_server, coordinator");
}

TEST_F(SupervisorTest, TheDestructorStopsWhatStillRuns) {
  Start("sim_server", kSleeper);
  Start("stubborn", kStubborn);
  ASSERT_TRUE(WaitForFile(tmp_.path() / "stubborn.ready", 10s));
  sup_.reset();  // SIGTERM, the default 3 s grace, SIGKILL
  for (const pid_t pid : pids_) EXPECT_TRUE(Gone(pid));
}

TEST_F(SupervisorTest, AProgramThatCannotRunIsAnError) {
  Start("sim_server", kSleeper);
  const ChildSpec missing{"robot3", {(tmp_.path() / "nope").string()}, tmp_.path() / "r3.log"};
  try {
    sup_->Start(missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot3: cannot execute"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sup_->size(), 2U);
  pids_.push_back(sup_->result(1).pid);
  EXPECT_FALSE(sup_->result(1).running());
  EXPECT_NE(LastErrorLine(tmp_.path() / "r3.log").find("error: robot3: cannot execute"),
            std::string::npos);
  const ChildSpec bad_log{"robot1", {"/bin/true"}, tmp_.path() / "no" / "such" / "dir.log"};
  EXPECT_THROW(sup_->Start(bad_log), std::runtime_error);
}

TEST_F(SupervisorTest, AnInheritedIgnoredSigchldDoesNotHideTheStatus) {
  struct sigaction ignore {};
  struct sigaction old {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGCHLD, &ignore, &old);
  Start("robot0", kExitThree);
  const Outcome outcome = Supervise(sup_.get(), FastPolicy(0));
  ::sigaction(SIGCHLD, &old, nullptr);
  ASSERT_EQ(outcome.kind, Outcome::Kind::kChildFailed);
  EXPECT_EQ(sup_->result(0).exit_code, 3);
}

TEST(StopSignalsTest, RecordsTheFirstSignalInsteadOfDying) {
  {
    const StopSignals signals;
    EXPECT_EQ(StopSignals::Received(), 0);
    ::raise(SIGTERM);
    EXPECT_EQ(StopSignals::Received(), SIGTERM);
  }
  const StopSignals again;  // a fresh guard starts from nothing
  EXPECT_EQ(StopSignals::Received(), 0);
  ::raise(SIGINT);
  EXPECT_EQ(StopSignals::Received(), SIGINT);
}

TEST(LogTailTest, FindsTheLastErrorLineOrTheLastLine) {
  TempDir tmp;
  const auto log = tmp.Write("a.log", "starting\nerror: first\n  error: second\nshutting down\n\n");
  EXPECT_EQ(LastErrorLine(log), "error: second");
  EXPECT_EQ(LastErrorLine(tmp.Write("b.log", "one\ntwo\n")), "two");
  EXPECT_EQ(LastErrorLine(tmp.Write("p.log",
                                    "[04:46:49.290] [info] robot 0: ready\n"
                                    "[04:47:20.845] [error] error: robot 0: no message for 30 s\n"
                                    "[04:47:20.900] [info] robot 0: bye\n")),
            "error: robot 0: no message for 30 s");
  EXPECT_EQ(LastErrorLine(tmp.Write("c.log", "")), "");
  EXPECT_EQ(LastErrorLine(tmp.path() / "missing.log"), "");
  std::string big(200'000, 'x');
  big.append("\nerror: at the end\n");
  EXPECT_EQ(LastErrorLine(tmp.Write("d.log", big)), "error: at the end");
}

}  // namespace
}  // namespace dcada::launch
