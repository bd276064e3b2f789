// `dcada qos-sweep` over real processes: a lossy transport makes the writers retransmit, a
// reliable world channel keeps the task exactly as without loss, a best-effort one under loss
// makes the simulator apply fallbacks and changes the episodes; a second invocation resumes.
// With root or CAP_NET_RAW the runs are captured and the wire columns are checked too; without,
// the test says so and runs the rest with --no-capture.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/wire/live_capture.h"

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool CanCapture(const fs::path& dir) {
  try {
    LiveCapture probe("lo", DomainFilter(0), dir / "probe.pcap");
  } catch (const std::exception& e) {
    std::cout << "note: no live capture here (needs root or CAP_NET_RAW): " << e.what()
              << "; the wire columns are not checked\n";
    return false;
  }
  fs::remove(dir / "probe.pcap");
  return true;
}

int QosSweep(const fs::path& dir, const fs::path& variants, bool capture, const char* log) {
  const std::string command = std::string(DCADA_BINARY_DIR)
                                  .append("/dcada qos-sweep --env mapping --level H3 ")
                                  .append("--method shared --budget 1000 --timeout 120 ")
                                  .append("--no-plots --variants ")
                                  .append(variants.string())
                                  .append(capture ? "" : " --no-capture")
                                  .append(" --out ")
                                  .append((dir / "sweep").string())
                                  .append(" > ")
                                  .append((dir / log).string())
                                  .append(".out 2> ")
                                  .append((dir / log).string())
                                  .append(".err");
  const fs::path cwd = fs::current_path();
  fs::current_path(DCADA_SOURCE_DIR);  // the experiment names its checkpoint relative to it
  const int status = std::system(command.c_str());
  fs::current_path(cwd);
  return status;
}

TEST(QosSweep, LossRetransmitsUnderReliableAndChangesTheTaskUnderBestEffort) {
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_qos_sweep_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const bool capture = CanCapture(dir);
  const fs::path variants = dir / "variants.pbtxt";
  std::ofstream(variants) << R"(
variant { name: "clean" transport: "loopback" world_qos: "reliable" action_timeout_ms: 0 }
variant { name: "reliable_lossy" transport: "lossy_5" world_qos: "reliable" action_timeout_ms: 0 }
variant { name: "best_effort_lossy" transport: "lossy_20" world_qos: "best_effort_keep_last_1"
          action_timeout_ms: 20 }
)";
  ASSERT_EQ(QosSweep(dir, variants, capture, "first"), 0) << "see " << (dir / "first.err").string();

  const fs::path sweep = dir / "sweep";
  std::map<std::string, nlohmann::json> rows;
  std::istringstream lines(ReadText(sweep / "qos_sweep.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    rows[j["variant"].get<std::string>()] = j;
  }
  ASSERT_EQ(rows.size(), 3U);
  for (const auto& [name, row] : rows) {
    EXPECT_TRUE(row["ok"].get<bool>()) << name << ": " << row["error"];
    EXPECT_EQ(row["steps"], 1000) << name;
    EXPECT_FALSE(fs::exists(sweep / "runs" / name / "capture.pcap")) << name;
    if (capture) {
      EXPECT_GT(row["wire_rtps_bytes"]["world"].get<std::uint64_t>(), 0U) << name;
      EXPECT_GT(row["wire_rtps_bytes"]["team"].get<std::uint64_t>(), 0U) << name;
      EXPECT_GT(row["wire_rtps_bytes"]["discovery"].get<std::uint64_t>(), 0U) << name;
    } else {
      EXPECT_TRUE(row["wire_rtps_bytes"].is_null()) << name;
    }
  }
  // 5% of every packet lost: the reliable world writers retransmit, the task does not notice
  const auto rexmit = [&](const std::string& name) {
    return rows[name]["rexmit_bytes"]["world"].get<std::uint64_t>();
  };
  EXPECT_GT(rexmit("reliable_lossy"), rexmit("clean"));
  EXPECT_GT(rexmit("reliable_lossy"), 0U);
  EXPECT_EQ(rows["reliable_lossy"]["fallback_actions"], 0);
  const std::string clean = ReadText(sweep / "runs/clean/episodes.jsonl");
  ASSERT_FALSE(clean.empty());
  EXPECT_EQ(ReadText(sweep / "runs/reliable_lossy/episodes.jsonl"), clean);
  // 20% lost on a best-effort world channel: fallbacks, and other episodes
  EXPECT_GT(rows["best_effort_lossy"]["fallback_actions"].get<std::uint64_t>(), 0U);
  EXPECT_NE(ReadText(sweep / "runs/best_effort_lossy/episodes.jsonl"), clean);
  // and summary.json says how many
  const auto be_summary =
      nlohmann::json::parse(ReadText(sweep / "runs/best_effort_lossy/summary.json"));
  EXPECT_EQ(be_summary["fallback_actions"], rows["best_effort_lossy"]["fallback_actions"]);
  EXPECT_EQ(rows["clean"]["fallback_actions"], 0);

  // the tables: a header and one row per variant
  std::istringstream csv(ReadText(sweep / "qos_sweep.csv"));
  int csv_lines = 0;
  for (std::string line; std::getline(csv, line);) ++csv_lines;
  EXPECT_EQ(csv_lines, 4);
  EXPECT_NE(ReadText(sweep / "qos_sweep.md").find("| best_effort_lossy |"), std::string::npos);

  // a second invocation keeps every finished run
  const auto written = fs::last_write_time(sweep / "runs/reliable_lossy/summary.json");
  ASSERT_EQ(QosSweep(dir, variants, capture, "second"), 0)
      << "see " << (dir / "second.err").string();
  EXPECT_EQ(fs::last_write_time(sweep / "runs/reliable_lossy/summary.json"), written);
  const std::string second = ReadText(dir / "second.err");
  EXPECT_NE(second.find("[3/3] best_effort_lossy: already finished"), std::string::npos) << second;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::wire
