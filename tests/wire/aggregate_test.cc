// Error bars over identical runs: Describe's statistics and AggregateWire over wire.json files.
#include "common/wire/aggregate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace dcada::wire {
namespace {

namespace fs = std::filesystem;

TEST(Aggregate, DescribeGivesMeanSampleSdAndATInterval) {
  const auto d = Describe({1.0, 2.0, 3.0});
  EXPECT_EQ(d["n"], 3);
  EXPECT_DOUBLE_EQ(d["mean"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(d["sd"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(d["min"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(d["max"].get<double>(), 3.0);
  const double half = 4.303 / std::sqrt(3.0);
  EXPECT_DOUBLE_EQ(d["ci95"][0].get<double>(), 2.0 - half);
  EXPECT_DOUBLE_EQ(d["ci95"][1].get<double>(), 2.0 + half);
  EXPECT_TRUE(Describe({5.0})["sd"].is_null());
  EXPECT_DOUBLE_EQ(StudentT975(1), 12.706);
  EXPECT_DOUBLE_EQ(StudentT975(100), 1.96);
  EXPECT_THROW(StudentT975(0), std::invalid_argument);
}

void WriteWire(const fs::path& dir, double team_bytes, bool valid) {
  fs::create_directories(dir);
  std::ofstream(dir / "wire.json") << nlohmann::json{
      {"valid", valid},
      {"channels",
       {{"team", {{"total", {{"packets", 10}, {"udp_bytes", 100}, {"rtps_bytes", team_bytes}}}}}}},
      {"team", {{"samples_on_wire", 7}}}};
}

TEST(Aggregate, OverRunsAndRefusesAnInvalidCapture) {
  const fs::path dir = fs::path(::testing::TempDir()) / "dcada_wire_aggregate_test";
  fs::remove_all(dir);
  WriteWire(dir / "a", 90, true);
  WriteWire(dir / "b", 110, true);
  const auto a = AggregateWire({dir / "a", dir / "b"});
  const auto& team = a["channels"]["team"]["rtps_bytes"];
  EXPECT_DOUBLE_EQ(team["mean"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(team["sd"].get<double>(), std::sqrt(200.0));
  EXPECT_DOUBLE_EQ(a["channels"]["team"]["packets"]["sd"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(a["team_samples_on_wire"]["mean"].get<double>(), 7.0);
  const std::string md = AggregateMarkdown(a);
  EXPECT_NE(md.find("| team | rtps_bytes | 2 | 100 |"), std::string::npos) << md;
  WriteWire(dir / "c", 100, false);
  EXPECT_THROW(AggregateWire({dir / "a", dir / "c"}), std::runtime_error);
  EXPECT_THROW(AggregateWire({dir / "a", dir / "missing"}), std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dcada::wire
