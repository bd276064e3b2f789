// The analysis of a committed capture of a short real distributed run, against counts the run's
// own processes wrote (tests/wire/fixtures/README.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "common/wire/analysis.h"
#include "common/wire/endpoint_qos.h"
#include "common/wire/report.h"
#include "common/wire/validity.h"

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

TEST_F(Fixture, EveryEndpointsQosFromDiscovery) {
  const WireResult& r = result();
  ASSERT_EQ(r.endpoints.size(), r.endpoints_mapped);
  std::size_t team_writers = 0, team_readers = 0;
  for (const Endpoint& e : r.endpoints) {
    const auto j = EndpointJson(e);
    EXPECT_EQ(j["guid"].get<std::string>().size(), 35U);
    EXPECT_FALSE(j["type"].get<std::string>().empty()) << j.dump();
    if (ChannelOfTopic(e.info.topic) == Channel::kTeam) {
      // the run's team_qos: reliable_keep_all (configs/transport/qos.pbtxt)
      EXPECT_EQ(j["reliability"], "reliable") << j.dump();
      EXPECT_EQ(j["history"], "keep_all") << j.dump();
      EXPECT_EQ(j["durability"], "volatile") << j.dump();
      ++(e.writer ? team_writers : team_readers);
    }
    if (ChannelOfTopic(e.info.topic) == Channel::kObservation) {
      // world_qos reliable: keep-last 10, 1000 ms max blocking
      EXPECT_EQ(j["reliability"], "reliable") << j.dump();
      if (e.writer) {
        EXPECT_EQ(j["history"], "keep_last 10") << j.dump();
        EXPECT_EQ(j["max_blocking_ms"], 1000.0) << j.dump();
      }
      EXPECT_EQ(j["deadline_ms"], "infinite") << j.dump();
    }
  }
  EXPECT_EQ(team_writers, 4U);       // the coordinator's announce, return, decision, event
  EXPECT_GE(team_readers, 4U * 4U);  // each robot reads the four
  const std::string text = EndpointsText(r);
  EXPECT_NE(text.find("Topic: dcada_team_return"), std::string::npos);
  EXPECT_NE(text.find("Reliability: RELIABLE"), std::string::npos);
}

TEST_F(Fixture, TimeSeriesSumsToTheTotals) {
  const WireResult& r = result();
  const std::size_t seconds = static_cast<std::size_t>(r.last_time_s - r.first_time_s) + 1;
  ASSERT_GE(seconds, 1U);  // the fixture's run is short: under a second of traffic
  for (std::size_t c = 0; c < kChannelCount; ++c) {
    const Series& s = r.channel_series[c];
    ASSERT_EQ(s.size(), seconds);
    std::uint64_t packets = 0, bytes = 0, samples = 0;
    for (const SeriesBin& b : s) {
      packets += b.packets;
      bytes += b.rtps_bytes;
      samples += b.samples;
    }
    const Cell total = r.ChannelTotal(static_cast<Channel>(c));
    EXPECT_EQ(packets, total.packets) << ChannelName(static_cast<Channel>(c));
    EXPECT_EQ(bytes, total.rtps_bytes) << ChannelName(static_cast<Channel>(c));
    std::uint64_t topic_samples = 0;
    for (const auto& [name, t] : r.topics) {
      if (t.channel == static_cast<Channel>(c)) topic_samples += t.samples;
    }
    EXPECT_EQ(samples, topic_samples) << ChannelName(static_cast<Channel>(c));
  }
  for (const auto& [name, t] : r.topics) {
    std::uint64_t bytes = 0, samples = 0;
    for (const SeriesBin& b : r.topic_series.at(name)) {
      bytes += b.rtps_bytes;
      samples += b.samples;
    }
    EXPECT_EQ(bytes, t.rtps_bytes) << name;
    EXPECT_EQ(samples, t.samples) << name;
  }
  const std::string csv = TimeseriesCsv(r);
  EXPECT_EQ(csv.rfind("second,scope,name,packets,rtps_bytes,samples\n", 0), 0U);
}

TEST_F(Fixture, ValidAndEveryWrittenSampleOnTheWire) {
  const Validity v = Validate(result(), ReadRunCounts(kFixtures / "small_run"), {});
  EXPECT_TRUE(v.valid) << (v.reasons.empty() ? "" : v.reasons.front());
  EXPECT_TRUE(v.missing_samples.empty()) << v.missing_samples.dump();
  // without the sidecar of a dcada capture the drops are unknown: a warning, not a verdict
  EXPECT_EQ(v.warnings.size(), 1U);
  // a transport that drops nothing and a topic whose samples vanished: invalid
  RunCounts counts = ReadRunCounts(kFixtures / "small_run");
  counts.topics["dcada_team_return"].samples = result().topics.at("dcada_team_return").samples + 1;
  const Validity bad = Validate(result(), counts, {});
  EXPECT_FALSE(bad.valid);
  CaptureContext lossy;
  lossy.loss_reason = "injected loss";
  EXPECT_TRUE(Validate(result(), counts, lossy).valid);
  // a capture whose kernel dropped frames
  CaptureContext dropped;
  CaptureStats stats;
  stats.frames = result().frames;
  stats.ps_drop = 3;
  dropped.stats.emplace_back(stats);
  const Validity d = Validate(result(), ReadRunCounts(kFixtures / "small_run"), dropped);
  EXPECT_FALSE(d.valid);
  ASSERT_EQ(d.reasons.size(), 1U);
  EXPECT_NE(d.reasons[0].find("dropped 3"), std::string::npos) << d.reasons[0];
}

TEST(Validity, SamplesOfATopicReadOnlyByItsWriterAreExplained) {
  // the coordinator reads its own status topic only: its samples never go on the wire
  WireResult r;
  const GuidPrefix coordinator = {1, 2, 3};
  const GuidPrefix robot = {4, 5, 6};
  const std::string topic = "dcada_log_status_coordinator";
  r.endpoints.push_back({EndpointInfo{Guid{coordinator, 0x102}, topic, "T", {}}, true});
  r.endpoints.push_back({EndpointInfo{Guid{coordinator, 0x207}, topic, "T", {}}, false});
  r.topics[topic].writers = 1;
  RunCounts counts;
  counts.topics[topic].samples = 2;
  Validity v = Validate(r, counts, {});
  EXPECT_TRUE(v.valid);
  ASSERT_EQ(v.missing_samples.size(), 1U);
  EXPECT_EQ(v.missing_samples[0]["missing"], 2);
  EXPECT_TRUE(v.missing_samples[0]["explained"].get<bool>());
  // a reader in another process: the samples should have been sent
  r.endpoints.push_back({EndpointInfo{Guid{robot, 0x207}, topic, "T", {}}, false});
  v = Validate(r, counts, {});
  EXPECT_FALSE(v.valid);
  EXPECT_FALSE(v.missing_samples[0]["explained"].get<bool>());
}

}  // namespace
}  // namespace dcada::wire
