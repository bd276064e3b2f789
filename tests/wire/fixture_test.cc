// The analysis of a committed capture of a short real distributed run, against counts the run's
// own processes wrote (tests/wire/fixtures/README.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/wire/analysis.h"
#include "common/wire/report.h"

namespace dcada::wire {
namespace {

const std::filesystem::path kFixtures =
    std::filesystem::path(DCADA_SOURCE_DIR) / "tests/wire/fixtures";

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  return nlohmann::json::parse(in);
}

std::uint64_t Counter(const std::string& process, const char* key) {
  return ReadJson(kFixtures / "small_run/proc" / (process + ".json"))["counters"][key]
      .get<std::uint64_t>();
}

class Fixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new WireResult(AnalyzeCaptureFile(kFixtures / "small_run.pcap"));
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }
  static const WireResult& result() { return *result_; }

 private:
  static inline WireResult* result_ = nullptr;
};

TEST_F(Fixture, TeamSamplesAreTheCoordinatorsTeamMessages) {
  const auto summary = ReadJson(kFixtures / "small_run/summary.json");
  std::uint64_t samples = 0;
  for (const auto& [name, t] : result().topics) {
    if (t.channel == Channel::kTeam) samples += t.samples;
  }
  EXPECT_EQ(samples, summary["team_messages"].get<std::uint64_t>());
  EXPECT_GE(result().ChannelTotal(Channel::kTeam).data, samples);
}

TEST_F(Fixture, ObservationSamplesPerRobotAreWhatEachRobotReceived) {
  const auto steps =
      ReadJson(kFixtures / "small_run/summary.json")["steps_used"].get<std::uint64_t>();
  for (int i = 0; i < 4; ++i) {
    const std::string topic = "dcada_world_observation_r" + std::to_string(i);
    ASSERT_TRUE(result().topics.count(topic)) << topic;
    const TopicStats& t = result().topics.at(topic);
    EXPECT_EQ(t.channel, Channel::kObservation);
    EXPECT_EQ(t.samples, Counter("robot" + std::to_string(i), "observations")) << topic;
    EXPECT_EQ(t.samples, steps) << topic;  // one observation per robot per step
    EXPECT_GE(t.data_submessages, t.samples);
  }
}

TEST_F(Fixture, ActionSamplesAreWhatTheRobotsWrote) {
  std::uint64_t written = 0;
  for (int i = 0; i < 4; ++i) written += Counter("robot" + std::to_string(i), "samples_written");
  EXPECT_EQ(result().topics.at("dcada_world_action").samples, written);
}

TEST_F(Fixture, EverythingIsAttributedAndAddsUp) {
  const WireResult& r = result();
  EXPECT_GT(r.ChannelTotal(Channel::kDiscovery).rtps_bytes, 0U);
  EXPECT_EQ(r.malformed_datagrams, 0U);
  EXPECT_EQ(r.ChannelTotal(Channel::kUnmapped).rtps_bytes, 0U);
  std::uint64_t packets = 0, udp = 0, rtps = 0;
  for (const auto& row : r.cells) {
    for (const Cell& c : row) {
      packets += c.packets;
      udp += c.udp_bytes;
      rtps += c.rtps_bytes;
    }
  }
  EXPECT_EQ(packets, r.datagrams);
  EXPECT_EQ(udp, r.udp_bytes);
  EXPECT_EQ(rtps, r.udp_bytes - r.at(Channel::kNonRtps, Kind::kOther).udp_bytes);
}

TEST_F(Fixture, ReportHasTheRunsCounts) {
  const RunCounts counts = ReadRunCounts(kFixtures / "small_run");
  ASSERT_TRUE(counts.scalar_feedback_bytes);
  const auto j = WireJson(result(), counts);
  EXPECT_EQ(j["schema"], "dcada.wire.v1");
  EXPECT_EQ(j["team"]["scalar_feedback_bytes"].get<std::uint64_t>(), *counts.scalar_feedback_bytes);
  EXPECT_GT(j["team"]["ratio"].get<double>(), 1.0);
  EXPECT_EQ(counts.samples_written.size(), 6U);
  const std::string md = WireMarkdown(result(), counts);
  EXPECT_NE(md.find("| team |"), std::string::npos);
  EXPECT_NE(md.find("dcada_world_observation_r0"), std::string::npos);
}

}  // namespace
}  // namespace dcada::wire
