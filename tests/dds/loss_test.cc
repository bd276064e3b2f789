// Loss that costs milliseconds (docs/WIRE.md §Loss): at 20 % packet loss a best-effort world
// channel with resends (transport.resend_ms) repairs every lost observation or action by
// sending the step again, never by a fallback, so the run is identical to the loss-free one.
#include <gtest/gtest.h>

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
using test::RunFlags;
using test::TempDir;

TEST(Loss, ResendsRepairTwentyPercentLossWithoutChangingTheRun) {
  TempDir tmp;
  const std::vector<std::string> flags = RunFlags("dcada", "12000");
  std::vector<std::string> local_args = flags;
  local_args.insert(local_args.begin(), {"run", "--out", (tmp.path() / "local").string()});
  Child local(Dcada(local_args), tmp.path() / "run.log");
  ASSERT_EQ(local.Wait(), 0) << local.log();

  const fs::path run = tmp.path() / "lossy";
  std::vector<std::string> args = flags;
  args.insert(args.begin(),
              {"launch", "--out", run.string(), "--security", "off", "--transport", "lossy_20",
               "--qos", "best_effort_keep_last_1", "--resend-ms", "0.5", "--timeout", "200"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");
  ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
  EXPECT_EQ(ReadFile(run / "episodes.jsonl"), ReadFile(tmp.path() / "local" / "episodes.jsonl"));
  const auto sim = nlohmann::json::parse(ReadFile(run / "proc" / "sim_server.json"));
  EXPECT_GT(sim["counters"]["resent"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(sim["counters"]["fallback_actions"].get<std::uint64_t>(), 0U);
  const auto summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
  EXPECT_EQ(summary["fallback_actions"].get<std::uint64_t>(), 0U);
  std::uint64_t answered_again = 0;
  for (int r = 0; r < 4; ++r) {
    const auto robot =
        nlohmann::json::parse(ReadFile(run / "proc" / ("robot" + std::to_string(r) + ".json")));
    answered_again += robot["counters"]["resent"].get<std::uint64_t>();
  }
  EXPECT_GT(answered_again, 0U);
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
