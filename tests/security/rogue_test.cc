// The protocol enforced (docs/SECURITY.md): a secured run with a hostile participant in its
// domain (dcada_rogue: no certificate, an identity of its own CA that grants it every topic, a
// valid robot 1 identity)
// reads nothing, none of its writes is accepted and the run ends as an undisturbed one; without
// security the same rogue fails the run naming the topic; bad security files stop the launch
// before any process starts, naming the file.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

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

constexpr const char* kBudget = "20000";

void SecurityInit(const fs::path& dir, std::uint32_t domain, const fs::path& log) {
  Child init(Dcada({"security", "init", dir.string(), "--domain", std::to_string(domain)}), log);
  ASSERT_EQ(init.Wait(), 0) << init.log();
}

// the in-process run's episodes: what every distributed run of the experiment must give
std::string Undisturbed(const fs::path& tmp) {
  std::vector<std::string> args = RunFlags("dcada", kBudget);
  args.insert(args.begin(), {"run", "--out", (tmp / "local").string()});
  Child run(Dcada(args), tmp / "run.log");
  EXPECT_EQ(run.Wait(), 0) << run.log();
  return ReadFile(tmp / "local" / "episodes.jsonl");
}

std::unique_ptr<Child> StartRogue(const fs::path& tmp, std::uint32_t domain,
                                  const std::vector<std::string>& id) {
  std::vector<std::string> argv = {
      DCADA_ROGUE, "--domain", std::to_string(domain), "--out", (tmp / "rogue.json").string(),
      "--seconds", "120"};
  argv.insert(argv.end(), id.begin(), id.end());
  auto rogue = std::make_unique<Child>(argv, tmp / "rogue.log");
  std::this_thread::sleep_for(300ms);  // there before the run's processes
  return rogue;
}

struct Mode {
  const char* name;
  bool with_identity;  ///< the rogue has an identity (else: no DDS Security at all)
  bool run_ca;         ///< the identity is the run's own robot 1 (else another CA's)
};

class RogueTest : public ::testing::TestWithParam<Mode> {};

TEST_P(RogueTest, ASecuredRunGivesARogueNothingAndTakesNothingFromIt) {
  const Mode& mode = GetParam();
  TempDir tmp;
  const std::uint32_t domain =
      TestDomain(40 + static_cast<int>(mode.with_identity) * 2 + static_cast<int>(mode.run_ca));
  const fs::path pki = tmp.path() / "pki";
  SecurityInit(pki, domain, tmp.path() / "init.log");
  std::vector<std::string> identity;
  if (mode.with_identity) {
    // the run's robot 1, or the rogue's own CA granting it every topic it attacks
    identity = mode.run_ca ? std::vector<std::string>{"--security-dir", pki.string(), "--identity",
                                                      "robot1"}
                           : std::vector<std::string>{"--own-ca", (tmp.path() / "own").string()};
  }
  const std::string expected = Undisturbed(tmp.path());
  ASSERT_FALSE(expected.empty());

  const std::unique_ptr<Child> rogue = StartRogue(tmp.path(), domain, identity);
  const fs::path dist = tmp.path() / "dist";
  std::vector<std::string> args = RunFlags("dcada", kBudget);
  args.insert(args.begin(),
              {"launch", "--out", dist.string(), "--domain", std::to_string(domain),
               "--share-domain", "--security", "sign", "--security-dir", pki.string()});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
  rogue->Wait(0s);  // SIGTERM: it writes what it saw
  EXPECT_EQ(ReadFile(dist / "episodes.jsonl"), expected);

  const Json r = Json::parse(ReadFile(tmp.path() / "rogue.json"));
  EXPECT_EQ(r["participant"], "created") << r.dump();
  const Json& a = r["attacks"];
  EXPECT_EQ(a["read"]["read"], 0) << r.dump();
  EXPECT_EQ(a["read"]["max_matched"], 0) << r.dump();
  for (const char* w : {"report", "decision", "action", "abort", "status"}) {
    SCOPED_TRACE(w);
    EXPECT_EQ(a[w]["max_matched"], 0) << r.dump();  // no reader of the run took its samples
    if (mode.with_identity && mode.run_ca) {
      // robot 1's permissions grant none of these topics: Cyclone refuses the endpoint
      EXPECT_FALSE(a[w]["created"].get<bool>()) << r.dump();
    } else {
      // created (its own CA grants it everything, or no security at all), and it tried
      EXPECT_TRUE(a[w]["created"].get<bool>()) << r.dump();
      EXPECT_GT(a[w]["written"].get<int>(), 0) << r.dump();
    }
  }
  EXPECT_FALSE(a["read"]["created"].get<bool>() && mode.with_identity && mode.run_ca);
  const Json processes = Json::parse(ReadFile(dist / "processes.json"));
  EXPECT_EQ(processes["security"], "sign");
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

std::string ModeName(const ::testing::TestParamInfo<Mode>& p) { return p.param.name; }
INSTANTIATE_TEST_SUITE_P(EveryIdentity, RogueTest,
                         ::testing::Values(Mode{"NoCertificate", false, false},
                                           Mode{"OwnCaGrantingEverything", true, false},
                                           Mode{"ValidRobot1Identity", true, true}),
                         ModeName);

TEST(Security, WithoutSecurityTheRogueFailsTheRunNamingTheTopic) {
  TempDir tmp;
  const std::uint32_t domain = TestDomain(47);
  const std::unique_ptr<Child> rogue = StartRogue(tmp.path(), domain, {});
  const fs::path dist = tmp.path() / "dist";
  std::vector<std::string> args = RunFlags("dcada", kBudget);
  args.insert(args.begin(), {"launch", "--out", dist.string(), "--domain", std::to_string(domain),
                             "--share-domain", "--security", "off"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  EXPECT_EQ(launcher.Wait(), 1);
  rogue->Wait(0s);
  const std::string log = launcher.log();
  EXPECT_NE(log.find("on topic dcada_"), std::string::npos) << log;
  EXPECT_NE(log.find("not one of the run's"), std::string::npos) << log;
  EXPECT_NE(log.find("of participant"), std::string::npos) << log;  // its GUID
  EXPECT_FALSE(fs::exists(dist / "summary.json"));
  EXPECT_FALSE(fs::exists(dist / "episodes.jsonl"));
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

TEST(Security, ACertificateOfAnotherCaStopsTheLaunchNamingTheFile) {
  TempDir tmp;
  const std::uint32_t domain = TestDomain(48);
  const fs::path pki = tmp.path() / "pki";
  const fs::path other = tmp.path() / "other";
  SecurityInit(pki, domain, tmp.path() / "init.log");
  SecurityInit(other, domain, tmp.path() / "init-other.log");
  fs::copy_file(other / "robot0" / "cert.pem", pki / "robot0" / "cert.pem",
                fs::copy_options::overwrite_existing);
  const fs::path dist = tmp.path() / "dist";
  std::vector<std::string> args = RunFlags("dcada", kBudget);
  args.insert(args.begin(), {"launch", "--out", dist.string(), "--domain", std::to_string(domain),
                             "--share-domain", "--security-dir", pki.string()});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  EXPECT_EQ(launcher.Wait(), 2);
  const std::string log = launcher.log();
  EXPECT_NE(log.find((pki / "robot0" / "cert.pem").string()), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(dist / "summary.json"));
  EXPECT_FALSE(fs::exists(dist / "logs"));  // no process was started

  // the same with a governance for another domain
  std::vector<std::string> wrong = args;
  wrong[4] = std::to_string(domain + 1);
  SecurityInit(pki, domain, tmp.path() / "init-again.log");  // a valid robot0 again
  Child again(Dcada(wrong), tmp.path() / "launch-again.log");
  EXPECT_EQ(again.Wait(), 2);
  EXPECT_NE(again.log().find("governance.xml: does not allow domain"), std::string::npos)
      << again.log();
}

}  // namespace
}  // namespace dcada::dds
