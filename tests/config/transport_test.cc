// the transport section: shipped profiles, QoS table, validation messages, round trip
#include <gtest/gtest.h>

#include <string>

#include "common/config/experiment.h"
#include "common/config/transport.h"
#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

using test::ConfigErrorOf;

TEST(Transport, ShippedProfilesAndQosTable) {
  EXPECT_EQ(TransportProfileNames(),
            (std::vector<std::string>{"loopback", "lossy_1", "lossy_20", "lossy_5", "udp"}));
  EXPECT_NE(TransportProfileXml("loopback").find("<ParticipantIndex>auto</ParticipantIndex>"),
            std::string_view::npos);
  EXPECT_NE(TransportProfileXml("lossy_5").find("<XmitLossiness>50</XmitLossiness>"),
            std::string_view::npos);
  EXPECT_EQ(TransportProfileXml("loopback").find("XmitLossiness"), std::string_view::npos);
  EXPECT_EQ(ConfigErrorOf([] { TransportProfileXml("wifi"); }),
            "unknown transport profile 'wifi'; allowed: loopback, lossy_1, lossy_20, lossy_5, udp");

  const QosProfile reliable = LoadQosProfile("reliable");  // ROS 2's default profile
  EXPECT_EQ(reliable.reliability, Reliability::kReliable);
  EXPECT_EQ(reliable.history_depth, 10);
  EXPECT_EQ(reliable.durability, Durability::kVolatile);
  const QosProfile sensor = LoadQosProfile("sensor_data");
  EXPECT_EQ(sensor.reliability, Reliability::kBestEffort);
  EXPECT_EQ(sensor.history_depth, 5);
  EXPECT_EQ(LoadQosProfile("reliable_keep_all").history_depth, 0);
  EXPECT_GT(LoadQosProfile("reliable_monitored").deadline_ms, 0.0);
  EXPECT_NE(ConfigErrorOf([] { LoadQosProfile("fast"); }).find("allowed: reliable, sensor_data"),
            std::string::npos);
}

TEST(Transport, DefaultsAndFlags) {
  const Experiment def = LoadExperiment(std::nullopt);
  EXPECT_EQ(def.transport.profile, "loopback");
  EXPECT_EQ(def.transport.world.name, "reliable");
  EXPECT_EQ(def.transport.team.name, "reliable_keep_all");
  EXPECT_EQ(def.transport.action_timeout_ms, 0.0);
  Overrides o;
  o.transport = "lossy_20";
  o.world_qos = "sensor_data";
  o.action_timeout_ms = 20.0;
  const Experiment e = LoadExperiment(std::nullopt, o);
  EXPECT_EQ(e.transport.profile, "lossy_20");
  EXPECT_EQ(e.transport.world, LoadQosProfile("sensor_data"));
  EXPECT_EQ(e.transport.action_timeout_ms, 20.0);
  // the resolved text reads back as the same experiment
  EXPECT_EQ(LoadExperimentText(ExperimentToText(e), "resolved"), e);
}

TEST(Transport, ResendsLetABestEffortWorldChannelWaitForEveryAction) {
  Overrides o;
  o.world_qos = "best_effort_keep_last_1";
  o.resend_ms = 0.5;
  const config::Experiment e = LoadExperiment(std::nullopt, o);
  EXPECT_EQ(e.transport.resend_ms, 0.5);
  EXPECT_EQ(e.transport.action_timeout_ms, 0.0);
  EXPECT_EQ(LoadExperiment(std::nullopt, {}).transport.resend_ms, 0.0);
  o.resend_ms = -1.0;
  EXPECT_NE(ConfigErrorOf([&] { LoadExperiment(std::nullopt, o); }).find("resend_ms"),
            std::string::npos);
}

TEST(Transport, ErrorsNameTheFlagOrFieldAndTheReason) {
  Overrides o;
  o.world_qos = "sensor_data";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, o); }),
            "configs/experiments/default.pbtxt (embedded):20:3: field "
            "'transport.action_timeout_ms': must be positive with a best-effort world channel "
            "('sensor_data') unless resend_ms is: a lost observation or action would stall the "
            "step");
  Overrides team;
  team.team_qos = "sensor_data";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, team); }),
            "--team-qos: 'sensor_data' is best effort; the team channel must be reliable");
  Overrides bad;
  bad.transport = "wifi";
  EXPECT_EQ(
      ConfigErrorOf([&] { LoadExperiment(std::nullopt, bad); }),
      "--transport: unknown value 'wifi'; allowed: loopback, lossy_1, lossy_20, lossy_5, udp, "
      "env");
  test::TempDir dir;
  dir.Write("t.pbtxt", "transport {\n  robot_timeout_s: -1\n}\n");
  const std::string file = (dir.path() / "t.pbtxt").string();
  EXPECT_EQ(
      ConfigErrorOf([&] { LoadExperiment(dir.path() / "t.pbtxt"); }),
      file + ":2:3: field 'transport.robot_timeout_s': -1 is out of range; allowed (0, 3600]");
}

}  // namespace
}  // namespace dcada::config
