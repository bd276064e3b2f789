// Per-topic QoS in a real run (docs/DISTRIBUTED.md §QoS per topic, §QoS events, §dcada top): a
// user qos_file profile with a 1 ms deadline on dcada_team_event (a few samples a run) is
// missed and counted; a reliable reader of the test's own on dcada_world_observation_r2 (best
// effort by --topic-qos) is incompatible and counted, per topic, in the proc files and
// summary.json; dcada top shows the run while it goes and ends equal to the proc files.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "common/config/transport.h"
#include "common/dds/dds_support.h"
#include "common/protocol/topics.h"
#include "dcada.h"
#include "tests/dds/process_test_util.h"

namespace dcada::dds {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using test::Child;
using test::Dcada;
using test::ProcessesMentioning;
using test::ReadFile;
using test::RunFlags;
using test::TempDir;
using test::TestDomain;

constexpr const char* kTightProfile = R"(profile {
  name: "tight_deadline"
  reliability: "reliable"
  history_depth: 10
  durability: "volatile"
  deadline_ms: 1
  liveliness_lease_ms: 0
  latency_budget_ms: 0
  max_blocking_ms: 1000
}
)";

// `dcada top RUN --once --json`: its one line
Json TopOnce(const fs::path& run, const fs::path& log) {
  Child top(Dcada({"top", run.string(), "--once", "--json"}), log);
  EXPECT_EQ(top.Wait(std::chrono::seconds(30)), 0) << top.log();
  const std::string out = top.log();
  const std::size_t at = out.find("{\"run\"");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no JSON line from dcada top: " << out;
    return Json::object();
  }
  return Json::parse(out.substr(at, out.find('\n', at) - at));
}

TEST(Qos, PerTopicOverridesAndTheirEventsAreCountedAndTopShowsTheRun) {
  TempDir tmp;
  const fs::path run = tmp.path() / "run";
  const fs::path qos_file = tmp.path() / "user_qos.pbtxt";
  std::ofstream(qos_file) << kTightProfile;
  const std::uint32_t domain = TestDomain(5);
  const std::string obs2 = protocol::ObservationTopic(2);

  // the test's own reader of robot 2's observations, reliable: incompatible with a best-effort
  // writer, so never matched (the run does not count it as a foreign reader)
  Participant observer(domain, config::TransportProfileXml("loopback"));
  const dds_entity_t topic = MakeTopic(observer.get(), &dcada_dds_Observation_desc, obs2);
  const QosPtr reliable = MakeQos(config::LoadQosProfile("reliable"));
  const dds_entity_t reader =
      Check(dds_create_reader(observer.get(), topic, reliable.get(), nullptr), "reader");

  std::vector<std::string> args = RunFlags("shared", "40000");
  args.insert(args.begin(),
              {"launch", "--out", run.string(), "--domain", std::to_string(domain),
               "--share-domain", "--security", "off", "--qos-file", qos_file.string(),
               "--topic-qos", std::string(protocol::kEventTopic) + "=tight_deadline", "--topic-qos",
               obs2 + "=sensor_data", "--resend-ms", "0.5", "--timeout", "200"});
  Child launcher(Dcada(args), tmp.path() / "launch.log");

  // while it runs: the coordinator's live file appears, and top reads it
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(run / "live" / "coordinator.json") && launcher.running() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const Json during = TopOnce(run, tmp.path() / "top1.log");
  EXPECT_EQ(during["run"]["budget"].get<std::uint64_t>(), 40000U);
  EXPECT_LE(during["run"]["steps_used"].get<std::uint64_t>(), 40000U);
  EXPECT_FALSE(during["processes"].empty());
  EXPECT_TRUE(during["topics"].contains(obs2)) << during.dump();

  ASSERT_EQ(launcher.Wait(), 0) << launcher.log();
  dds_requested_incompatible_qos_status_t own{};
  Check(dds_get_requested_incompatible_qos_status(reader, &own), "incompatible status");
  EXPECT_GT(own.total_count, 0U);
  EXPECT_EQ(own.last_policy_id, DDS_RELIABILITY_QOS_POLICY_ID);

  // the proc files: each topic's QoS as configured, and its events
  const Json sim = Json::parse(ReadFile(run / "proc" / "sim_server.json"));
  const Json& sim_qos = sim["counters"]["qos"];
  EXPECT_EQ(sim_qos[obs2]["profile"], "sensor_data");
  EXPECT_EQ(sim_qos[obs2]["reliability"], "best_effort");
  EXPECT_EQ(sim_qos[protocol::ObservationTopic(0)]["profile"], "reliable");
  EXPECT_EQ(sim_qos[protocol::kStatusTopicPrefix + std::string("sim_server")]["group"], "control");
  EXPECT_GT(sim_qos[obs2]["events"]["offered_incompatible_qos"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(sim_qos[obs2]["events"]["last_policy_id"].get<int>(), DDS_RELIABILITY_QOS_POLICY_ID);
  EXPECT_EQ(sim_qos[protocol::ObservationTopic(0)]["events"]["offered_incompatible_qos"], 0);
  const Json coord = Json::parse(ReadFile(run / "proc" / "coordinator.json"));
  const Json& event_qos = coord["counters"]["qos"][protocol::kEventTopic];
  EXPECT_EQ(event_qos["profile"], "tight_deadline");
  EXPECT_EQ(event_qos["deadline_ms"].get<double>(), 1.0);
  EXPECT_GT(event_qos["events"]["offered_deadline_missed"].get<std::uint64_t>(), 0U);
  EXPECT_EQ(coord["counters"]["qos"][protocol::kAnnounceTopic]["events"]["offered_deadline_missed"],
            0);
  const Json robot = Json::parse(ReadFile(run / "proc" / "robot1.json"));
  EXPECT_GT(robot["counters"]["qos"][protocol::kEventTopic]["events"]["requested_deadline_missed"]
                .get<std::uint64_t>(),
            0U);

  // summary.json: the same per topic, over every process
  const Json summary = Json::parse(ReadFile(run / "summary.json"));
  const Json& topics = summary["qos_events"]["topics"];
  EXPECT_GT(topics[obs2]["offered_incompatible_qos"].get<std::uint64_t>(), 0U);
  EXPECT_GT(topics[protocol::kEventTopic]["offered_deadline_missed"].get<std::uint64_t>(), 0U);
  EXPECT_GT(topics[protocol::kEventTopic]["requested_deadline_missed"].get<std::uint64_t>(), 0U);
  EXPECT_FALSE(topics.contains(protocol::kAnnounceTopic));
  EXPECT_GE(summary["qos_events"]["offered_deadline_missed"].get<std::uint64_t>(),
            topics[protocol::kEventTopic]["offered_deadline_missed"].get<std::uint64_t>());

  // the resolved experiment records the override and the user profile, needing no other file
  const std::string experiment = ReadFile(run / "experiment.pbtxt");
  EXPECT_NE(experiment.find("profile: \"tight_deadline\""), std::string::npos);
  EXPECT_EQ(experiment.find("qos_file"), std::string::npos);

  // top after the run: finished, its per-topic samples those of the proc files
  const Json after = TopOnce(run, tmp.path() / "top2.log");
  EXPECT_EQ(after["run"]["state"], "finished");
  EXPECT_EQ(after["run"]["steps_used"], summary["steps_used"]);
  EXPECT_EQ(after["processes"].size(), 6U);
  std::map<std::string, std::uint64_t> samples;
  for (const char* name : {"sim_server", "robot0", "robot1", "robot2", "robot3", "coordinator"}) {
    const Json p = Json::parse(ReadFile(run / "proc" / (std::string(name) + ".json")));
    for (const auto& [t, c] : p["counters"]["topics"].items()) {
      samples[t] += c["samples"].get<std::uint64_t>();
    }
  }
  ASSERT_EQ(after["topics"].size(), samples.size());
  for (const auto& [t, n] : samples) {
    EXPECT_EQ(after["topics"][t]["samples"].get<std::uint64_t>(), n) << t;
  }
  EXPECT_GT(samples[obs2], 0U);
  EXPECT_TRUE(ProcessesMentioning(tmp.path().string()).empty());
}

}  // namespace
}  // namespace dcada::dds
