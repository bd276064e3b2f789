// `dcada sweep` as a library call on a small plan: results independent of --jobs, resume after
// an interruption, shards, skipping finished runs, refusing another sweep's results
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"
#include "tests/config/temp_dir.h"

namespace dcada::cli {
namespace {

namespace fs = std::filesystem;
using config::test::TempDir;

// 12 short runs: 100-step episodes, 1,500 steps each, the shipped checkpoints
constexpr const char* kPlan =
    "name: \"small\"\n"
    "budget: 1500\n"
    "config: \"short.pbtxt\"\n"
    "product {\n"
    "  env: [\"mapping\", \"warehouse\"]\n"
    "  level: [\"H3\"]\n"
    "  method: [\"dcada\", \"local_ft\", \"obs_norm\"]\n"
    "  seed: [0, 1]\n"
    "}\n";
constexpr std::size_t kRuns = 12;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class SweepTest : public ::testing::Test {
 protected:
  SweepTest() {
    tmp_.Write("short.pbtxt", "env_params { common { horizon: 100 } }\n");
    plan_ = tmp_.Write("small.pbtxt", kPlan);
  }

  // runs the sweep into dir; returns the exit status and the stdout line
  std::pair<int, nlohmann::json> Sweep(const std::string& dir, int jobs,
                                       const std::string& shard = "", std::size_t stop_after = 0) {
    SweepOptions opts;
    opts.plan = plan_.string();
    opts.jobs = jobs;
    opts.out = (tmp_.path() / dir).string();
    opts.shard = shard;
    opts.command_line = "dcada sweep --test";
    opts.stop_after_runs = stop_after;
    std::ostringstream out;
    const int rc = RunSweep(opts, out);
    return {rc, nlohmann::json::parse(out.str())};
  }

  // per finished run: summary.json without its wall-clock fields, and episodes.jsonl
  std::map<std::string, std::pair<nlohmann::json, std::string>> Results(const std::string& dir) {
    std::map<std::string, std::pair<nlohmann::json, std::string>> results;
    const fs::path root = tmp_.path() / dir;
    for (const auto& e : fs::recursive_directory_iterator(root / "runs")) {
      if (e.path().filename() != "summary.json") continue;
      nlohmann::json j = nlohmann::json::parse(ReadFile(e.path()));
      j.erase("wall_seconds");
      j.erase("steps_per_second");
      const fs::path run = e.path().parent_path();
      results[fs::relative(run, root).string()] = {j, ReadFile(run / "episodes.jsonl")};
    }
    return results;
  }

  TempDir tmp_;
  fs::path plan_;
};

TEST_F(SweepTest, JobsDoNotChangeResults) {
  const auto [rc1, line1] = Sweep("one", 1);
  const auto [rc2, line2] = Sweep("two", 2);
  EXPECT_EQ(rc1, 0);
  EXPECT_EQ(rc2, 0);
  EXPECT_EQ(line1["finished"], kRuns);
  EXPECT_EQ(line2["finished"], kRuns);
  const auto one = Results("one");
  ASSERT_EQ(one.size(), kRuns);
  EXPECT_EQ(one, Results("two"));
  // the layout, and every run is the plan's: budget, short episodes, the shipped checkpoint
  const auto& [summary, episodes] = one.at("runs/warehouse/H3/local_ft/clean/seed1");
  EXPECT_EQ(summary["steps_used"], 1500);
  EXPECT_EQ(summary["seed"], 1);
  EXPECT_EQ(summary["short_rollout_steps"], 25);
  EXPECT_NE(summary["policy"].get<std::string>().find("checkpoints/warehouse.pb"),
            std::string::npos);
  EXPECT_FALSE(episodes.empty());
  // runs of different seeds differ
  EXPECT_NE(one.at("runs/mapping/H3/dcada/clean/seed0").second,
            one.at("runs/mapping/H3/dcada/clean/seed1").second);

  // sweep.json: plan, command, totals
  const auto record = nlohmann::json::parse(ReadFile(tmp_.path() / "two" / "sweep.json"));
  EXPECT_EQ(record["status"], "complete");
  EXPECT_EQ(record["plan"]["name"], "small");
  EXPECT_EQ(record["plan"]["text"], kPlan);
  EXPECT_EQ(record["command_line"], "dcada sweep --test");
  EXPECT_EQ(record["jobs"], 2);
  EXPECT_EQ(record["totals"]["runs"], kRuns);
  EXPECT_EQ(record["totals"]["steps"], kRuns * 1500);
  EXPECT_TRUE(record.contains("git_revision"));
}

TEST_F(SweepTest, ARunOfTheSweepIsTheRunOfDcadaRun) {
  ASSERT_EQ(Sweep("sweep", 2).first, 0);
  RunOptions run;
  run.experiment.config_file = (tmp_.path() / "short.pbtxt").string();
  run.experiment.env = "mapping";
  run.experiment.level = "H3";
  run.experiment.seed = 1;
  run.method = "dcada";
  run.budget = 1500;
  run.out = (tmp_.path() / "single").string();
  run.progress_seconds = 0.0;
  std::ostringstream out;
  ASSERT_EQ(RunRun(run, out), 0);
  nlohmann::json single = nlohmann::json::parse(ReadFile(tmp_.path() / "single" / "summary.json"));
  single.erase("wall_seconds");
  single.erase("steps_per_second");
  const auto results = Results("sweep");
  const auto& [summary, episodes] = results.at("runs/mapping/H3/dcada/clean/seed1");
  EXPECT_EQ(summary, single);
  EXPECT_EQ(episodes, ReadFile(tmp_.path() / "single" / "episodes.jsonl"));
}

TEST_F(SweepTest, ResumingAfterAnInterruptionGivesTheUninterruptedResults) {
  const auto [rc, line] = Sweep("whole", 2);
  ASSERT_EQ(rc, 0);
  // stopped as by Ctrl-C once three runs have finished
  const auto [stopped_rc, stopped] = Sweep("resumed", 2, "", 3);
  EXPECT_EQ(stopped_rc, 130);
  EXPECT_EQ(stopped["status"], "stopped");
  const std::size_t done = Results("resumed").size();
  EXPECT_GE(done, 3U);
  EXPECT_LT(done, kRuns);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(tmp_.path() / "resumed" / "sweep.json"))["status"],
            "stopped");
  // a run left half-written (metadata, a torn episode file, a temporary) is redone
  const fs::path partial = tmp_.path() / "resumed" / "runs/warehouse/H3/obs_norm/clean/seed1";
  ASSERT_FALSE(fs::exists(partial / "summary.json"));
  fs::create_directories(partial);
  std::ofstream(partial / "metadata.json") << "{}";
  std::ofstream(partial / "episodes.jsonl") << "{\"purpose\": \"nomi";
  std::ofstream(partial / ".summary.json.tmp-1-0") << "{";

  const auto [resumed_rc, resumed] = Sweep("resumed", 2);
  EXPECT_EQ(resumed_rc, 0);
  EXPECT_EQ(resumed["skipped"], done);
  EXPECT_EQ(resumed["finished"], kRuns - done);
  EXPECT_EQ(Results("resumed"), Results("whole"));
  EXPECT_FALSE(fs::exists(partial / ".summary.json.tmp-1-0"));
}

TEST_F(SweepTest, ShardsTogetherAreTheWholeSweep) {
  ASSERT_EQ(Sweep("whole", 1).first, 0);
  const auto [rc1, first] = Sweep("sharded", 1, "1/2");
  EXPECT_EQ(rc1, 0);
  EXPECT_EQ(first["runs"], kRuns / 2);
  EXPECT_EQ(first["runs_in_plan"], kRuns);
  EXPECT_EQ(Results("sharded").size(), kRuns / 2);
  const auto [rc2, second] = Sweep("sharded", 2, "2/2");
  EXPECT_EQ(rc2, 0);
  EXPECT_EQ(second["finished"], kRuns / 2);
  EXPECT_EQ(second["skipped"], 0);
  EXPECT_EQ(Results("sharded"), Results("whole"));
  // each shard keeps its own record
  EXPECT_TRUE(fs::exists(tmp_.path() / "sharded" / "sweep-shard-1-of-2.json"));
  EXPECT_TRUE(fs::exists(tmp_.path() / "sharded" / "sweep-shard-2-of-2.json"));
}

TEST_F(SweepTest, FinishedRunsAreSkippedAndAnotherBudgetIsRefused) {
  ASSERT_EQ(Sweep("dir", 2).first, 0);
  const fs::path summary = tmp_.path() / "dir" / "runs/mapping/H3/dcada/clean/seed0/summary.json";
  const std::string before = ReadFile(summary);
  const auto [rc, again] = Sweep("dir", 2);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(again["skipped"], kRuns);
  EXPECT_EQ(again["finished"], 0);
  EXPECT_EQ(ReadFile(summary), before);  // not rerun: even the wall time is the same

  SweepOptions opts;
  opts.plan = plan_.string();
  opts.out = (tmp_.path() / "dir").string();
  opts.budget = 1000;
  std::ostringstream out;
  try {
    RunSweep(opts, out);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("with budget 1500, but this sweep runs"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ReadFile(summary), before);
}

TEST_F(SweepTest, BadOptionsAreErrors) {
  SweepOptions opts;
  opts.plan = plan_.string();
  std::ostringstream out;
  EXPECT_THROW(RunSweep(opts, out), std::invalid_argument);  // no --out
  opts.out = (tmp_.path() / "x").string();
  opts.shard = "3/2";
  EXPECT_THROW(RunSweep(opts, out), std::invalid_argument);
  opts.shard.clear();
  opts.plan = (tmp_.path() / "missing.pbtxt").string();
  EXPECT_THROW(RunSweep(opts, out), std::invalid_argument);
  EXPECT_FALSE(fs::exists(tmp_.path() / "x"));
}

}  // namespace
}  // namespace dcada::cli
