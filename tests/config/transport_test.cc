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
            "configs/experiments/default.pbtxt (embedded):23:3: field "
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

constexpr const char* kUserQos = R"(profile {
  name: "tight"
  reliability: "reliable"
  history_depth: 3
  durability: "volatile"
  deadline_ms: 2
  liveliness_lease_ms: 0
  latency_budget_ms: 0
  max_blocking_ms: 500
}
profile {
  name: "sensor_data"
  reliability: "best_effort"
  history_depth: 7
  durability: "volatile"
  deadline_ms: 0
  liveliness_lease_ms: 0
  latency_budget_ms: 0
  max_blocking_ms: 0
}
)";

TEST(TransportQos, GroupsDefaultToTheChannelsSoExistingConfigsStayAsTheyAre) {
  const Experiment def = LoadExperiment(std::nullopt);
  const TransportParams& t = def.transport;
  EXPECT_EQ(t.observation, t.world);
  EXPECT_EQ(t.action, t.world);
  EXPECT_EQ(t.rollout, t.team);  // as before: a rollout start always went with the team QoS
  EXPECT_TRUE(t.topic_qos.empty());
  EXPECT_TRUE(t.user_profiles.empty());
  for (const std::string& topic : QosTopicNames()) {
    TopicGroup g = TopicGroup::kLogger;
    ASSERT_TRUE(QosTopicGroup(topic, &g)) << topic;
    const QosProfile& q = TopicQosProfile(t, topic);
    EXPECT_EQ(q.name, g == TopicGroup::kObservations || g == TopicGroup::kActions
                          ? "reliable"
                          : "reliable_keep_all")
        << topic;
  }
  EXPECT_EQ(QosTopicNames().size(), 4U + 4U + 1U + 4U + 1U);
  TopicGroup g = TopicGroup::kTeam;
  EXPECT_FALSE(QosTopicGroup("dcada_log_control", &g));
  EXPECT_FALSE(QosTopicGroup("dcada_log_status_robot0", &g));
  // the resolved text has none of the new fields: the config hash of every earlier run holds
  const std::string text = ExperimentToText(def);
  for (const char* field :
       {"observation_qos", "action_qos", "rollout_qos", "topic_qos", "qos_profile", "qos_file"}) {
    EXPECT_EQ(text.find(field), std::string::npos) << field;
  }
}

TEST(TransportQos, GroupsAndTopicOverridesResolveAndRoundTrip) {
  Overrides o;
  o.observation_qos = "reliable_keep_last_1";
  o.action_qos = "reliable_monitored";
  o.topic_qos = {{"dcada_world_observation_r2", "sensor_data"},
                 {"dcada_team_event", "reliable_monitored"}};
  o.resend_ms = 0.5;
  const Experiment e = LoadExperiment(std::nullopt, o);
  const TransportParams& t = e.transport;
  EXPECT_EQ(TopicQosProfile(t, "dcada_world_observation_r0").name, "reliable_keep_last_1");
  EXPECT_EQ(TopicQosProfile(t, "dcada_world_observation_r2"), LoadQosProfile("sensor_data"));
  EXPECT_EQ(TopicQosProfile(t, "dcada_world_action_r3").name, "reliable_monitored");
  EXPECT_EQ(TopicQosProfile(t, "dcada_team_event").name, "reliable_monitored");
  EXPECT_EQ(TopicQosProfile(t, "dcada_team_return").name, "reliable_keep_all");
  EXPECT_EQ(TopicQosProfile(t, "dcada_world_rollout_start").name, "reliable_keep_all");
  EXPECT_EQ(LoadExperimentText(ExperimentToText(e), "resolved"), e);
}

TEST(TransportQos, UserProfilesAddAndReplaceByNameAndAreRecordedInline) {
  test::TempDir dir;
  dir.Write("qos.pbtxt", kUserQos);
  // relative to the experiment file's directory
  dir.Write("exp.pbtxt",
            "transport {\n  qos_file: \"qos.pbtxt\"\n  world_qos: \"sensor_data\"\n"
            "  action_timeout_ms: 20\n  topic_qos { topic: \"dcada_team_announce\" profile: "
            "\"tight\" }\n}\n");
  const Experiment e = LoadExperiment(dir.path() / "exp.pbtxt");
  const TransportParams& t = e.transport;
  EXPECT_EQ(t.world.name, "sensor_data");
  EXPECT_EQ(t.world.history_depth, 7);  // the user's values replace the shipped profile's
  const QosProfile& tight = TopicQosProfile(t, "dcada_team_announce");
  EXPECT_EQ(tight.name, "tight");
  EXPECT_EQ(tight.deadline_ms, 2.0);
  EXPECT_EQ(tight.history_depth, 3);
  ASSERT_EQ(t.user_profiles.size(), 2U);
  // the resolved text needs no qos_file: the user's profiles are in it
  const std::string text = ExperimentToText(e);
  EXPECT_EQ(text.find("qos_file"), std::string::npos);
  EXPECT_NE(text.find("name: \"tight\""), std::string::npos);
  EXPECT_EQ(LoadExperimentText(text, "resolved"), e);
  // as a flag, the file is relative to the working directory; here absolute
  Overrides o;
  o.qos_file = (dir.path() / "qos.pbtxt").string();
  o.topic_qos = {{"dcada_log_report", "tight"}};
  EXPECT_EQ(TopicQosProfile(LoadExperiment(std::nullopt, o).transport, "dcada_log_report").name,
            "tight");
}

TEST(TransportQos, ErrorsNameTheFileLineFieldAndAllowedValues) {
  Overrides unknown_topic;
  unknown_topic.topic_qos = {{"dcada_world_observation_r9", "reliable"}};
  const std::string topics =
      "dcada_world_observation_r0, dcada_world_observation_r1, dcada_world_observation_r2, "
      "dcada_world_observation_r3, dcada_world_action_r0, dcada_world_action_r1, "
      "dcada_world_action_r2, dcada_world_action_r3, dcada_world_rollout_start, "
      "dcada_team_announce, dcada_team_return, dcada_team_decision, dcada_team_event, "
      "dcada_log_report";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, unknown_topic); }),
            "--topic-qos: unknown value 'dcada_world_observation_r9'; allowed: " + topics);
  Overrides control;
  control.topic_qos = {{"dcada_log_control", "reliable"}};
  EXPECT_NE(ConfigErrorOf([&] {
              LoadExperiment(std::nullopt, control);
            }).find("--topic-qos: 'dcada_log_control' is a control-plane topic with a fixed QoS"),
            std::string::npos);
  Overrides unknown_profile;
  unknown_profile.topic_qos = {{"dcada_team_event", "fast"}};
  EXPECT_NE(ConfigErrorOf([&] {
              LoadExperiment(std::nullopt, unknown_profile);
            }).find("--topic-qos: unknown value 'fast'; allowed: reliable, sensor_data"),
            std::string::npos);
  Overrides best_effort_team_topic;
  best_effort_team_topic.topic_qos = {{"dcada_team_return", "sensor_data"}};
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, best_effort_team_topic); }),
            "--topic-qos: 'sensor_data' is best effort; dcada_team_return (a team topic) must be "
            "reliable");
  Overrides best_effort_rollout;
  best_effort_rollout.rollout_qos = "sensor_data";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, best_effort_rollout); }),
            "--rollout-qos: 'sensor_data' is best effort; the rollout control topic must be "
            "reliable");
  Overrides best_effort_topic;
  best_effort_topic.topic_qos = {{"dcada_world_action_r1", "sensor_data"}};
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, best_effort_topic); }),
            "configs/experiments/default.pbtxt (embedded):23:3: field "
            "'transport.action_timeout_ms': must be positive with a best-effort world topic "
            "dcada_world_action_r1 ('sensor_data') unless resend_ms is: a lost observation or "
            "action would stall the step");
  Overrides twice;
  twice.topic_qos = {{"dcada_team_event", "reliable"}, {"dcada_team_event", "reliable_keep_all"}};
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, twice); }),
            "--topic-qos: 'dcada_team_event' is given twice");

  // a user file: its own line and field, and a user experiment's override located in it
  test::TempDir dir;
  dir.Write("bad_qos.pbtxt", "profile {\n  name: \"x\"\n  reliability: \"sometimes\"\n}\n");
  const std::string bad = (dir.path() / "bad_qos.pbtxt").string();
  dir.Write("exp.pbtxt", "transport {\n  qos_file: \"bad_qos.pbtxt\"\n}\n");
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(dir.path() / "exp.pbtxt"); }),
            bad +
                ":3:3: field 'profile[0].reliability': unknown value 'sometimes'; allowed: "
                "reliable, best_effort");
  dir.Write("exp2.pbtxt", "transport {\n  qos_file: \"missing.pbtxt\"\n}\n");
  EXPECT_NE(ConfigErrorOf([&] {
              LoadExperiment(dir.path() / "exp2.pbtxt");
            }).find("missing.pbtxt: cannot read config file"),
            std::string::npos);
  dir.Write("exp3.pbtxt",
            "transport {\n  topic_qos {\n    topic: \"dcada_team_event\"\n    profile: "
            "\"sensor_data\"\n  }\n}\n");
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(dir.path() / "exp3.pbtxt"); }),
            (dir.path() / "exp3.pbtxt").string() +
                ":4:5: field 'transport.topic_qos[0].profile': 'sensor_data' is best effort; "
                "dcada_team_event (a team topic) must be reliable");
}

TEST(TransportQos, EventsAddUpAndNameTheirCounts) {
  QosEvents a;
  a.offered_deadline_missed = 2;
  QosEvents b;
  b.requested_incompatible_qos = 1;
  b.last_policy_id = 11;
  EXPECT_FALSE(QosEvents{}.Any());
  a.Add(b);
  EXPECT_TRUE(a.Any());
  EXPECT_EQ(a.offered_deadline_missed, 2U);
  EXPECT_EQ(a.requested_incompatible_qos, 1U);
  EXPECT_EQ(a.last_policy_id, 11);
  const auto named = a.Named();
  ASSERT_EQ(named.size(), 7U);
  EXPECT_EQ(named.front().first, "offered_deadline_missed");
  EXPECT_EQ(named.back().first, "last_policy_id");
  EXPECT_EQ(named.back().second, 11);
}

}  // namespace
}  // namespace dcada::config
