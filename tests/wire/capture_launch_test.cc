// `dcada launch --capture` of a short real run: the team channel on the wire is what the
// coordinator wrote. Needs root or CAP_NET_RAW; without it the test says so and is skipped.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "common/wire/live_capture.h"

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return nlohmann::json::parse(in);
}

// `dcada launch EXTRA --security off --config <the fixture's run> --out DIR`; its exit status
int Launch(const fs::path& dir, const std::string& extra) {
  const fs::path source(DCADA_SOURCE_DIR);
  const std::string command =
      std::string(DCADA_BINARY_DIR)
          // without DDS Security: signed payloads carry the crypto header and footer, so the
          // payload sizes would differ from the application's by design (docs/SECURITY.md)
          .append("/dcada launch ")
          .append(extra)
          .append(" --security off --timeout 90 --config ")
          .append((source / "tests/wire/fixtures/small_run/experiment.pbtxt").string())
          .append(" --out ")
          .append(dir.string())
          .append(" > ")
          .append((dir / "launch.out").string())
          .append(" 2> ")
          .append((dir / "launch.err").string());
  // the experiment names its checkpoint relative to the repository
  const fs::path cwd = fs::current_path();
  fs::current_path(source);
  const int status = std::system(command.c_str());
  fs::current_path(cwd);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(CaptureLaunch, AStarvedCaptureIsReportedInvalid) {
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_capture_starved_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    LiveCapture probe("lo", DomainFilter(0), dir / "probe.pcap", CaptureOptions{});
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no live capture here (needs root or CAP_NET_RAW): " << e.what();
  }
  fs::remove(dir / "probe.pcap");
  fs::remove(dir / "probe.json");
  // the capture thread sleeps through the run with a kernel buffer of a few frames
  ASSERT_EQ(Launch(dir, "--capture --capture-stall-ms 4000 --capture-buffer-kib 64"), 3)
      << "see " << (dir / "launch.err").string();
  const auto wire = ReadJson(dir / "wire.json");
  EXPECT_FALSE(wire["valid"].get<bool>());
  EXPECT_GT(wire["capture"]["ps_drop"].get<std::uint64_t>(), 0U) << wire["capture"].dump();
  ASSERT_FALSE(wire["invalid_reasons"].empty());
  EXPECT_NE(wire["invalid_reasons"][0].get<std::string>().find("ps_drop"), std::string::npos)
      << wire["invalid_reasons"].dump();
  const auto stats = ReadJson(dir / "capture.json");
  EXPECT_EQ(stats["ps_drop"], wire["capture"]["ps_drop"]);
  EXPECT_EQ(stats["buffer_bytes"], 64 * 1024);
  std::ifstream err(dir / "launch.err");
  const std::string log((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("INVALID CAPTURE"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CaptureLaunch, TeamChannelOnTheWireIsWhatTheCoordinatorWrote) {
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_capture_launch_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    LiveCapture probe("lo", DomainFilter(0), dir / "probe.pcap", CaptureOptions{});
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no live capture here (needs root or CAP_NET_RAW): " << e.what();
  }
  ASSERT_EQ(Launch(dir, "--capture"), 0) << "see " << (dir / "launch.err").string();
  ASSERT_TRUE(fs::exists(dir / "capture.pcap"));
  const auto wire = ReadJson(dir / "wire.json");
  const auto summary = ReadJson(dir / "summary.json");
  // the method's team messages and the checkpoint markers
  const std::uint64_t team =
      summary["team_messages"].get<std::uint64_t>() + summary["checkpoints"].get<std::uint64_t>();
  EXPECT_EQ(wire["team"]["samples_on_wire"].get<std::uint64_t>(), team);
  EXPECT_GE(wire["channels"]["team"]["total"]["data"].get<std::uint64_t>(), team);
  // one observation sample per robot and batch step
  const auto sim = ReadJson(dir / "proc" / "sim_server.json");
  EXPECT_EQ(sim["counters"]["steps"], summary["steps_used"]);
  for (int i = 0; i < 4; ++i) {
    const std::string topic = "dcada_world_observation_r" + std::to_string(i);
    EXPECT_EQ(wire["topics"][topic]["samples"], sim["counters"]["lock_steps"]) << topic;
  }
  EXPECT_GT(wire["channels"]["discovery"]["total"]["rtps_bytes"].get<std::uint64_t>(), 0U);

  // what the writers counted is what went on the wire: every sample of the world and team
  // topics once, with the payload size the application computed (Cyclone's serializer)
  int compared = 0;
  for (const auto& [topic, t] : wire["topics"].items()) {
    if (topic.rfind("dcada_world_", 0) != 0 && topic.rfind("dcada_team_", 0) != 0) continue;
    ASSERT_TRUE(t.contains("application")) << topic;
    EXPECT_EQ(t["samples_missing_on_wire"], 0) << topic;
    EXPECT_EQ(t["payload_bytes_difference"], 0) << topic;
    EXPECT_GT(t["application"]["serialized_bytes"].get<std::uint64_t>(), 0U) << topic;
    ++compared;
  }
  EXPECT_EQ(compared, 4 + 4 + 1 + 4);  // observations x4, actions x4, rollout start, team x4
  EXPECT_EQ(wire["channels"]["team"]["application"]["samples_written"].get<std::uint64_t>(), team);
  // a clean capture: nothing dropped, valid, and every endpoint's QoS listed
  EXPECT_TRUE(wire["valid"].get<bool>()) << wire["invalid_reasons"].dump();
  EXPECT_EQ(wire["capture"]["ps_drop"], 0);
  EXPECT_EQ(wire["capture"]["files"][0]["stats"]["frames"], wire["capture"]["frames"]);
  EXPECT_EQ(wire["endpoints"].size(), wire["capture"]["endpoints_mapped"].get<std::size_t>());
  EXPECT_TRUE(fs::exists(dir / "wire_timeseries.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::wire
