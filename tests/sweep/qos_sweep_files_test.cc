// `dcada qos-sweep`'s variants file (parsing, errors, selection) and its table rows read from a
// run directory's files
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "common/config/config_error.h"
#include "common/sweep/qos_plan.h"
#include "common/sweep/qos_table.h"
#include "tests/config/temp_dir.h"

namespace dcada::sweep {
namespace {

namespace fs = std::filesystem;
using config::test::ConfigErrorOf;
using config::test::TempDir;

std::string ErrorOf(const std::string& text) {
  return ConfigErrorOf([&] { LoadQosPlanText(text, "v.pbtxt"); });
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(QosPlanTest, ParsesVariantsAndAppliesOnlyWhatTheyList) {
  const QosPlan plan = LoadQosPlanText(
      "budget: 3000\n"
      "variant { name: \"a\" transport: \"lossy_5\" }\n"
      "variant { name: \"b_2\" description: \"x\" world_qos: \"best_effort_keep_last_1\"\n"
      "          action_timeout_ms: 15 }\n",
      "v.pbtxt");
  ASSERT_EQ(plan.budget, std::optional<std::uint64_t>(3000));
  ASSERT_EQ(plan.variants.size(), 2U);
  config::Overrides base;
  base.method = "shared";
  base.world_qos = "reliable_keep_last_1";
  const config::Overrides a = plan.variants[0].Apply(base);
  EXPECT_EQ(a.transport, std::optional<std::string>("lossy_5"));
  EXPECT_EQ(a.world_qos, std::optional<std::string>("reliable_keep_last_1"));  // kept
  EXPECT_EQ(a.method, std::optional<std::string>("shared"));
  EXPECT_FALSE(a.action_timeout_ms.has_value());
  const config::Overrides b = plan.variants[1].Apply(base);
  EXPECT_FALSE(b.transport.has_value());
  EXPECT_EQ(b.world_qos, std::optional<std::string>("best_effort_keep_last_1"));
  EXPECT_EQ(b.action_timeout_ms, std::optional<double>(15.0));
}

TEST(QosPlanTest, ErrorsNameTheLineTheFieldAndTheAllowedValues) {
  const std::string unknown = ErrorOf(
      "variant { name: \"a\" }\nvariant { name: \"b\"\n"
      "  transport: \"lossy_7\" }\n");
  EXPECT_NE(unknown.find("v.pbtxt:3"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("transport"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("lossy_20"), std::string::npos) << unknown;  // an allowed value
  const std::string qos = ErrorOf("variant { name: \"a\" world_qos: \"fast\" }\n");
  EXPECT_NE(qos.find("world_qos"), std::string::npos) << qos;
  EXPECT_NE(qos.find("best_effort_keep_last_1"), std::string::npos) << qos;
  EXPECT_NE(ErrorOf("variant { name: \"a\" }\nvariant { name: \"a\" }\n").find("duplicate"),
            std::string::npos);
  EXPECT_NE(ErrorOf("variant { name: \"A b\" }\n").find("[a-z0-9_]+"), std::string::npos);
  EXPECT_NE(ErrorOf("budget: 5\n").find("variant"), std::string::npos);
  EXPECT_NE(ErrorOf("variant { name: \"a\" action_timeout_ms: -1 }\n").find("out of range"),
            std::string::npos);
}

TEST(QosPlanTest, SelectsByNameInTheGivenOrder) {
  const QosPlan plan = LoadQosPlanText(
      "variant { name: \"a\" } variant { name: \"b\" } variant { name: \"c\" }", "v.pbtxt");
  EXPECT_EQ(SelectVariants(plan, "").size(), 3U);
  const auto chosen = SelectVariants(plan, "c,a");
  ASSERT_EQ(chosen.size(), 2U);
  EXPECT_EQ(chosen[0].name, "c");
  EXPECT_EQ(chosen[1].name, "a");
  try {
    SelectVariants(plan, "a,d");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown profile 'd'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed: a, b, c"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SelectVariants(plan, "a,a"), std::invalid_argument);
}

TEST(QosPlanTest, TheShippedVariantsCoverTheIssuesComparisons) {
  const QosPlan plan =
      LoadQosPlan(fs::path(DCADA_SOURCE_DIR) / "configs" / "transport" / "qos_sweep.pbtxt");
  std::set<std::string> transports, world;
  for (const QosVariant& v : plan.variants) {
    transports.insert(v.transport.value_or("loopback"));
    world.insert(v.world_qos.value_or("reliable"));
    // a best-effort world channel always comes with an action timeout
    if (v.world_qos && v.world_qos->find("best_effort") == 0) {
      EXPECT_GT(v.action_timeout_ms.value_or(0.0), 0.0) << v.name;
    }
  }
  EXPECT_EQ(transports, (std::set<std::string>{"loopback", "lossy_1", "lossy_5", "lossy_20"}));
  EXPECT_TRUE(world.count("reliable") && world.count("reliable_keep_last_1") &&
              world.count("best_effort_keep_last_1"));
}

TEST(QosTableTest, ARowReadsTheRunsOwnFiles) {
  const TempDir tmp;
  const fs::path run = tmp.path() / "runs" / "v";
  Write(run / "summary.json",
        R"({"steps_used": 1000, "wall_seconds": 2.5, "steps_per_second": 400.0,
            "mean_reward": 12.5, "success_rate": 0.25, "mean_progress": null})");
  Write(run / "proc" / "sim_server.json",
        R"({"counters": {"step_rtt_p50_us": 210.0, "step_rtt_p99_us": 900.5,
            "step_rtt_max_us": 5000.0, "fallback_actions": 7, "late_actions": 2,
            "topics": {"dcada_world_observation_r0": {"rexmit_bytes": 300},
                       "dcada_log_report": {"rexmit_bytes": 40}}}})");
  Write(run / "proc" / "robot0.json",
        R"({"counters": {"topics": {"dcada_world_action_r0": {"rexmit_bytes": 24},
                                    "dcada_log_status_robot0": {"rexmit_bytes": 132}}}})");
  Write(run / "proc" / "coordinator.json",
        R"({"counters": {"topics": {"dcada_team_return": {"rexmit_bytes": 28}}}})");
  Write(run / "wire.json",
        R"({"channels": {"observation": {"total": {"rtps_bytes": 1000}},
                         "action": {"total": {"rtps_bytes": 500}},
                         "rollout_start": {"total": {"rtps_bytes": 20}},
                         "team": {"total": {"rtps_bytes": 300}},
                         "logger": {"total": {"rtps_bytes": 70}},
                         "discovery": {"total": {"rtps_bytes": 9000}},
                         "non_rtps": {"total": {"rtps_bytes": 2}}}})");
  const QosRow row = ReadQosRow(run);
  EXPECT_TRUE(row.ok);
  EXPECT_EQ(row.steps, 1000U);
  EXPECT_EQ(row.steps_per_s, 400.0);
  EXPECT_EQ(row.rtt_p99_us, 900.5);
  EXPECT_EQ(row.fallback_actions, 7U);
  EXPECT_EQ(row.late_actions, 2U);
  EXPECT_EQ(row.rexmit.world, 324U);
  EXPECT_EQ(row.rexmit.team, 28U);
  EXPECT_EQ(row.rexmit.logger, 172U);
  ASSERT_TRUE(row.wire.has_value());
  EXPECT_EQ(row.wire->world, 1520U);
  EXPECT_EQ(row.wire->team, 300U);
  EXPECT_EQ(row.wire->logger, 70U);
  EXPECT_EQ(row.wire->discovery, 9000U);
  EXPECT_EQ(row.wire->total, 10892U);
  EXPECT_EQ(row.reward, std::optional<double>(12.5));
  EXPECT_FALSE(row.progress.has_value());

  const Table t = QosTable({row});
  ASSERT_EQ(t.rows.size(), 1U);
  ASSERT_EQ(t.rows[0].size(), t.header.size());
  const auto cell = [&](const std::string& column) {
    for (std::size_t i = 0; i < t.header.size(); ++i) {
      if (t.header[i] == column) return t.rows[0][i];
    }
    return std::string("no such column");
  };
  EXPECT_EQ(cell("wire_world_bytes"), "1520");
  EXPECT_EQ(cell("rexmit_logger_bytes"), "172");
  EXPECT_EQ(cell("mean_progress"), "");
  EXPECT_EQ(cell("status"), "ok");
}

TEST(QosTableTest, AFailedRunSaysWhyAndHasNoWire) {
  const TempDir tmp;
  const fs::path run = tmp.path() / "v";
  Write(run / "processes.json", R"({"message": "robot1 (pid 7) was killed by SIGKILL"})");
  const QosRow row = ReadQosRow(run);
  EXPECT_FALSE(row.ok);
  EXPECT_EQ(row.error, "robot1 (pid 7) was killed by SIGKILL");
  EXPECT_FALSE(row.wire.has_value());
  const Table md = QosMarkdownTable({row});
  ASSERT_EQ(md.rows.size(), 1U);
  EXPECT_NE(md.rows[0][1].find("failed: robot1"), std::string::npos);
  EXPECT_EQ(ReadQosRow(tmp.path() / "absent").error, "not run");

  // a file with a field of the wrong type is an error that names the file
  Write(run / "summary.json", R"({"steps_used": "many"})");
  try {
    ReadQosRow(run);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dcada::sweep
