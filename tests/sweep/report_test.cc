// the report from a small synthetic set of summary.json files: known table entries, the
// paired t-intervals, merging directories, formatting, and the files `dcada report` writes
#include "common/sweep/report.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"
#include "common/sweep/run_record.h"
#include "tests/config/temp_dir.h"
#include "tests/sweep/synthetic_runs.h"

namespace dcada::sweep {
namespace {

using config::test::TempDir;
using test::Fake;
using test::ReadFile;
using test::WriteRun;
using test::WriteSyntheticSweep;

const Table* FindCsv(const Report& r, const std::string& name) {
  for (const Table& t : r.csv) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const std::vector<std::string>* FindRow(const Table& t, const std::vector<std::string>& prefix) {
  for (const auto& row : t.rows) {
    if (std::equal(prefix.begin(), prefix.end(), row.begin())) return &row;
  }
  return nullptr;
}

TEST(SweepReportTest, KnownTableEntries) {
  TempDir tmp;
  WriteSyntheticSweep(tmp.path());
  const RecordSet set = LoadRunRecords({tmp.path()});
  ASSERT_EQ(set.runs.size(), 30U);
  ReportSettings settings;
  settings.max_count["warehouse"] = 4;
  const Report report = BuildReport(set.runs, settings);

  // reward: dcada at mapping H3 is 10, 11, 12
  const Table* reward = FindCsv(report, "reward");
  ASSERT_NE(reward, nullptr);
  EXPECT_EQ(*FindRow(*reward, {"mapping", "dcada", "H3"}),
            (std::vector<std::string>{"mapping", "dcada", "H3", "3", "11.000000", "1.000000"}));
  // shared 8, 10, 12: std 2
  EXPECT_EQ((*FindRow(*reward, {"warehouse", "shared", "H0"}))[5], "2.000000");
  // the Markdown cell, and the ablation and stress runs kept out of the main table
  ASSERT_FALSE(report.sections.empty());
  const Section& rs = report.sections.front();
  EXPECT_EQ(rs.title, "Reward (clean, per level)");
  ASSERT_EQ(rs.tables.size(), 2U);  // warehouse first (config order), then mapping
  EXPECT_EQ(rs.tables[1].name, "mapping");
  EXPECT_EQ(rs.tables[1].header, (std::vector<std::string>{"method", "H0", "H3"}));
  EXPECT_EQ(rs.tables[1].rows[0],
            (std::vector<std::string>{"dcada", "11.00 ± 1.00", "11.00 ± 1.00"}));
  EXPECT_EQ(rs.tables[1].caption, "mean nominal-episode reward: mean ± std over 3 seeds");
  EXPECT_EQ(rs.tables[1].rows.size(), 2U);
  // success in percent
  EXPECT_EQ((*FindRow(*FindCsv(report, "success"), {"mapping", "shared", "H3"}))[4], "0.250000");

  // contrasts: dcada - shared = 2, 1, 0 per seed: mean 1, s = 1, t_{0.975,2} / sqrt(3)
  const Table* contrasts = FindCsv(report, "contrasts");
  ASSERT_NE(contrasts, nullptr);
  const auto* row = FindRow(*contrasts, {"mapping", "H3", "clean", "shared", "reward"});
  ASSERT_NE(row, nullptr);
  const double half = 4.302652729749464 / std::sqrt(3.0);
  EXPECT_EQ((*row)[5], "3");
  EXPECT_NEAR(std::stod((*row)[6]), 1.0, 1e-6);
  EXPECT_NEAR(std::stod((*row)[7]), 1.0 - half, 1e-6);
  EXPECT_NEAR(std::stod((*row)[8]), 1.0 + half, 1e-6);
  // success differences 0.25 each: a zero-width interval
  const auto* srow = FindRow(*contrasts, {"mapping", "H3", "clean", "shared", "success"});
  EXPECT_EQ((*srow)[7], "0.250000");
  EXPECT_EQ((*srow)[8], "0.250000");
  // no dcada run under noise: no contrast there
  EXPECT_EQ(FindRow(*contrasts, {"mapping", "H3", "noise"}), nullptr);

  // threshold sensitivity at H3: coverage {0.4, 0.6, 0.8, 0.95}; delivered {0, 1, 2, 3} to k = 4
  const Table* th = FindCsv(report, "threshold");
  ASSERT_NE(th, nullptr);
  EXPECT_EQ((*FindRow(*th, {"mapping", "dcada", "coverage", "0.500000"}))[5], "0.750000");
  EXPECT_EQ((*FindRow(*th, {"mapping", "dcada", "coverage", "0.900000"}))[5], "0.250000");
  EXPECT_EQ((*FindRow(*th, {"warehouse", "dcada", "delivered", "1.000000"}))[5], "0.750000");
  EXPECT_EQ((*FindRow(*th, {"warehouse", "dcada", "delivered", "3.000000"}))[5], "0.250000");
  EXPECT_EQ((*FindRow(*th, {"warehouse", "dcada", "delivered", "4.000000"}))[5], "0.000000");
  EXPECT_EQ(FindRow(*th, {"warehouse", "dcada", "delivered", "5.000000"}), nullptr);
  EXPECT_EQ((*FindRow(*th, {"warehouse", "shared", "delivered", "1.000000"}))[5], "0.500000");

  // ablation m4: 9, 10, 11 against 10, 11, 12: -1 on every seed
  const Table* ab = FindCsv(report, "ablations");
  ASSERT_NE(ab, nullptr);
  const auto* m4 = FindRow(*ab, {"mapping", "m4"});
  ASSERT_NE(m4, nullptr);
  EXPECT_EQ((*m4)[4], "10.000000");
  EXPECT_EQ((*m4)[8], "3.000000");  // accepted updates 1 + 0 + 2 + 0
  EXPECT_EQ((*m4)[9], "3");
  EXPECT_EQ((*m4)[10], "-1.000000");
  EXPECT_EQ((*m4)[11], "-1.000000");
  EXPECT_EQ((*m4)[12], "-1.000000");

  // stress: shared under noise at mapping H3
  const Table* stress = FindCsv(report, "stress");
  ASSERT_NE(stress, nullptr);
  EXPECT_EQ((*FindRow(*stress, {"mapping", "shared", "noise"}))[4], "1.000000");

  // runtime: dcada at mapping pooled over H0 and H3 (6 runs): median of 1, 1, 2, 2, 3, 3; the
  // m4 runs are their own row
  const Table* rt = FindCsv(report, "runtime");
  const auto* rtr = FindRow(*rt, {"mapping", "dcada", "none"});
  ASSERT_NE(rtr, nullptr);
  EXPECT_EQ((*rtr)[3], "6");
  EXPECT_EQ((*rtr)[5], "2.000000");
  EXPECT_EQ((*rtr)[7], "288.000000");
  EXPECT_EQ((*rtr)[8], "320.000000");  // 8 x (4 nominal + 36 evaluation rollouts)
  const auto* shared = FindRow(*rt, {"mapping", "shared", "none"});
  ASSERT_NE(shared, nullptr);
  EXPECT_EQ((*shared)[7], "0.000000");
  EXPECT_EQ((*shared)[8], "32.000000");  // the shared policy's 4 rollouts count too
  EXPECT_NE(FindRow(*rt, {"mapping", "dcada", "m4"}), nullptr);

  // every CSV is one the report command knows (to clear stale ones), and runs lists all
  for (const Table& t : report.csv) {
    const auto& names = ReportTableNames();
    EXPECT_NE(std::find(names.begin(), names.end(), t.name), names.end()) << t.name;
  }
  EXPECT_EQ(FindCsv(report, "runs")->rows.size(), 30U);
}

TEST(SweepReportTest, MarkdownShowsIntervalsAndUnequalSeedCounts) {
  TempDir tmp;
  WriteSyntheticSweep(tmp.path());
  // a fourth seed for dcada only at warehouse H0
  WriteRun(tmp.path(), {{"warehouse", "H0", "dcada", "none", "clean", 3}, 13.0, 0.5, {1}, 1.0});
  const Report report = BuildReport(LoadRunRecords({tmp.path()}).runs, {});
  const std::string md = RenderMarkdown(report, {"preamble line"}, {{"f.png", "a figure"}});
  EXPECT_NE(md.find("# dcada sweep report\n\npreamble line\n"), std::string::npos);
  // cells with different n say so
  EXPECT_NE(md.find("| dcada | 11.50 ± 1.29 (n=4) | 11.00 ± 1.00 (n=3) |"), std::string::npos)
      << md;
  // the contrast of mapping H3: 1.00 [1 - 2.48, 1 + 2.48], not excluding 0
  EXPECT_NE(md.find("| H3 | clean | shared | 3 | 1.00 [-1.48, 3.48] | 25.0 [25.0, 25.0] * |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| m4 | 3 | 4.0 | 10.00 ± 1.00 | 50.0 ± 0.0 | 3.0 | -1.00 [-1.00, -1.00] * |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("![a figure](f.png)"), std::string::npos);
  // the same input gives the same text
  EXPECT_EQ(md, RenderMarkdown(BuildReport(LoadRunRecords({tmp.path()}).runs, {}),
                               {"preamble line"}, {{"f.png", "a figure"}}));
}

TEST(SweepReportTest, MergesDirectoriesAndCountsDuplicatesOnce) {
  TempDir tmp;
  WriteSyntheticSweep(tmp.path() / "a");
  const Fake again{{"mapping", "H3", "dcada", "none", "clean", 0}, 10.0, 0.5, {0.5}, 1.0};
  WriteRun(tmp.path() / "b", again);
  WriteRun(tmp.path() / "b", {{"mapping", "H3", "dcada", "none", "clean", 7}, 20.0, 0.5, {}, 1.0});
  const RecordSet set = LoadRunRecords({tmp.path() / "a", tmp.path() / "b"});
  EXPECT_EQ(set.runs.size(), 31U);
  EXPECT_EQ(set.duplicates, 1U);
  EXPECT_THROW(LoadRunRecords({tmp.path() / "nope"}), std::runtime_error);
  // a broken summary names its file
  std::filesystem::create_directories(tmp.path() / "c");
  std::ofstream(tmp.path() / "c" / "summary.json") << "{\"schema\": \"dcada.run_summary.v1\"}";
  try {
    LoadRunRecords({tmp.path() / "c"});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json: field 'env' is missing"), std::string::npos)
        << e.what();
  }
}

TEST(SweepReportTest, PublishedBytesOfASummaryWrittenBeforeTheField) {
  // results version 1 wrote rollouts but not published_feedback_bytes: 8 x rollouts
  Fake f{{"mapping", "H0", "shared", "none", "clean", 0}, 1.0, 0.5, {0.5}, 1.0};
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(test::SummaryText(f));
  j["rollouts"] = 400;
  j["published_feedback_bytes"] = 123;  // as written: read, not recomputed
  EXPECT_EQ(ParseRunRecord(j.dump(), "new").published_feedback_bytes, 123U);
  j.erase("published_feedback_bytes");
  const RunRecord old = ParseRunRecord(j.dump(), "old");
  EXPECT_EQ(old.rollouts, 400U);
  EXPECT_EQ(old.scalar_feedback_bytes, 0U);
  EXPECT_EQ(old.published_feedback_bytes, 3200U);
  j.erase("rollouts");
  try {
    ParseRunRecord(j.dump(), "older.json");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("older.json: field 'rollouts' is missing"),
              std::string::npos)
        << e.what();
  }
}

TEST(SweepReportTest, StableFormatting) {
  EXPECT_EQ(Fixed(1.005, 2), "1.00");  // the double below 1.005
  EXPECT_EQ(Fixed(2.5, 0), "2");       // ties to even, as printf
  EXPECT_EQ(Fixed(-0.0001, 2), "0.00");
  EXPECT_EQ(Fixed(-0.004, 3), "-0.004");
  EXPECT_EQ(Fixed(-12.345678, 6), "-12.345678");
  Table t{"x", "", {"a", "b"}, {{"1,5", "say \"hi\""}, {"2", ""}}};
  EXPECT_EQ(RenderCsv(t), "a,b\n\"1,5\",\"say \"\"hi\"\"\"\n2,\n");
}

TEST(SweepReportTest, ReportCommandWritesMarkdownAndCsv) {
  TempDir tmp;
  WriteSyntheticSweep(tmp.path() / "sweep");
  std::ofstream(tmp.path() / "sweep" / "sweep.json")
      << R"({"plan": {"name": "synthetic"}, "shard": null, "status": "complete"})";
  cli::ReportOptions opts;
  opts.dirs = {(tmp.path() / "sweep").string()};
  opts.plots = false;
  // a stale table of an earlier report is removed
  std::filesystem::create_directories(tmp.path() / "sweep" / "report");
  std::ofstream(tmp.path() / "sweep" / "report" / "h3.csv") << "stale";
  std::ostringstream out;
  ASSERT_EQ(cli::RunReport(opts, out), 0);
  const auto line = nlohmann::json::parse(out.str());
  EXPECT_EQ(line["runs"], 30);
  const auto dir = tmp.path() / "sweep" / "report";
  const std::string md = ReadFile(dir / "report.md");
  EXPECT_NE(md.find("30 runs from "), std::string::npos);
  EXPECT_NE(md.find("Sweeps: synthetic (complete)."), std::string::npos);
  EXPECT_NE(md.find("## H3 design ablations of DC-Ada (clean)"), std::string::npos);
  EXPECT_EQ(md.find("## Figures"), std::string::npos);
  for (const char* name : {"reward", "success", "progress", "h3", "threshold", "contrasts",
                           "ablations", "stress", "runtime", "runs"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / (std::string(name) + ".csv"))) << name;
  }
  EXPECT_NE(ReadFile(dir / "h3.csv"), "stale");
  EXPECT_EQ(ReadFile(dir / "reward.csv").rfind("env,method,level,n,mean,std\n", 0), 0U);
}

// without a usable python the tables are written and a warning says why there are no figures
TEST(SweepReportTest, NoPythonIsAWarningNotAnError) {
  TempDir tmp;
  WriteSyntheticSweep(tmp.path());
  std::ostringstream log;
  const auto saved = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>(
      "capture", std::make_shared<spdlog::sinks::ostream_sink_mt>(log)));
  cli::ReportOptions opts;
  opts.dirs = {tmp.path().string()};
  opts.python = (tmp.path() / "no-such-python3").string();
  std::ostringstream out;
  const int rc = cli::RunReport(opts, out);
  spdlog::set_default_logger(saved);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(log.str().find("cannot run"), std::string::npos) << log.str();
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "report" / "report.md"));
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "report" / "reward.csv"));
  EXPECT_TRUE(nlohmann::json::parse(out.str())["figures"].empty());
}

TEST(SweepReportTest, NoRunsIsAnError) {
  TempDir tmp;
  cli::ReportOptions opts;
  opts.dirs = {tmp.path().string()};
  opts.plots = false;
  std::ostringstream out;
  EXPECT_THROW(cli::RunReport(opts, out), std::runtime_error);
}

}  // namespace
}  // namespace dcada::sweep
