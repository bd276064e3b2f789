// `dcada sweep` as a library call on a small plan: results independent of --jobs, resume after
// an interruption, shards, skipping finished runs, refusing another sweep's results, re-running
// the runs whose config hash changed
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"
#include "common/sweep/runner.h"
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

// 4 runs of two methods that both read sigma, for the config hash
constexpr const char* kSigmaPlan =
    "name: \"sigma\"\n"
    "budget: 1500\n"
    "config: \"short.pbtxt\"\n"
    "product {\n"
    "  env: [\"mapping\"]\n"
    "  level: [\"H3\"]\n"
    "  method: [\"dcada\", \"random_perturb\"]\n"
    "  seed: [0, 1]\n"
    "}\n";
constexpr std::size_t kSigmaRuns = 4;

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

// the config hash of each run in results (summary.json's)
std::map<std::string, std::string> Hashes(
    const std::map<std::string, std::pair<nlohmann::json, std::string>>& results) {
  std::map<std::string, std::string> hashes;
  for (const auto& [run, files] : results) hashes[run] = files.first["config_hash"];
  return hashes;
}

TEST_F(SweepTest, ARunOfAChangedConfigIsRerunAndAnUnchangedPlanSkipsEverything) {
  plan_ = tmp_.Write("sigma.pbtxt", kSigmaPlan);
  ASSERT_EQ(Sweep("dir", 2).first, 0);
  const auto first = Results("dir");
  ASSERT_EQ(first.size(), kSigmaRuns);
  // every run records its config hash, the same in summary.json and metadata.json
  const fs::path root = tmp_.path() / "dir";
  for (const auto& [run, files] : first) {
    const std::string hash = files.first["config_hash"];
    EXPECT_EQ(hash.size(), 64U) << run;
    const auto meta = nlohmann::json::parse(ReadFile(root / run / "metadata.json"));
    EXPECT_EQ(meta["config_hash"], hash) << run;
  }
  // runs of different seeds or methods have different configs
  EXPECT_NE(first.at("runs/mapping/H3/dcada/clean/seed0").first["config_hash"],
            first.at("runs/mapping/H3/dcada/clean/seed1").first["config_hash"]);
  EXPECT_NE(first.at("runs/mapping/H3/dcada/clean/seed0").first["config_hash"],
            first.at("runs/mapping/H3/random_perturb/clean/seed0").first["config_hash"]);

  // the unchanged plan again: every run is skipped, none rewritten
  const fs::path summary = root / "runs/mapping/H3/dcada/clean/seed0/summary.json";
  const std::string before = ReadFile(summary);
  const auto [rc, again] = Sweep("dir", 2);
  EXPECT_EQ(rc, 0);
  EXPECT_EQ(again["skipped"], kSigmaRuns);
  EXPECT_EQ(again["rerun"], 0);
  EXPECT_EQ(again["finished"], 0);
  EXPECT_EQ(ReadFile(summary), before);

  // sigma changed in the plan's config: every run reads it, so every run is run again
  tmp_.Write("short.pbtxt", "env_params { common { horizon: 100 } }\nmethod { sigma: 0.2 }\n");
  const auto [changed_rc, changed] = Sweep("dir", 2);
  EXPECT_EQ(changed_rc, 0);
  EXPECT_EQ(changed["status"], "complete");
  EXPECT_EQ(changed["skipped"], 0);
  EXPECT_EQ(changed["rerun"], kSigmaRuns);
  EXPECT_EQ(changed["finished"], kSigmaRuns);
  const auto second = Results("dir");
  ASSERT_EQ(second.size(), kSigmaRuns);
  const auto old_hashes = Hashes(first);
  const auto new_hashes = Hashes(second);
  for (const auto& [run, hash] : new_hashes) {
    EXPECT_NE(hash, old_hashes.at(run)) << run;
    EXPECT_EQ(hash.size(), 64U) << run;
    // the perturbations are of the new sigma: another run
    EXPECT_NE(second.at(run).second, first.at(run).second) << run;
  }
  const auto record = nlohmann::json::parse(ReadFile(root / "sweep.json"));
  EXPECT_EQ(record["totals"]["rerun"], kSigmaRuns);

  // the changed plan again: skipped, as the unchanged one
  const auto [rc3, third] = Sweep("dir", 1);
  EXPECT_EQ(rc3, 0);
  EXPECT_EQ(third["skipped"], kSigmaRuns);
  EXPECT_EQ(third["rerun"], 0);
  EXPECT_EQ(third["finished"], 0);
  EXPECT_EQ(Results("dir"), second);

  // a summary without a config hash (written before runs recorded one) is run again, alone,
  // and gives the same results with the hash
  const std::string stripped_run = "runs/mapping/H3/random_perturb/clean/seed1";
  nlohmann::ordered_json old =
      nlohmann::ordered_json::parse(ReadFile(root / stripped_run / "summary.json"));
  old.erase("config_hash");
  std::ofstream(root / stripped_run / "summary.json") << old.dump(2) << "\n";
  const auto [rc4, fourth] = Sweep("dir", 2);
  EXPECT_EQ(rc4, 0);
  EXPECT_EQ(fourth["skipped"], kSigmaRuns - 1);
  EXPECT_EQ(fourth["rerun"], 1);
  EXPECT_EQ(fourth["finished"], 1);
  EXPECT_EQ(Results("dir"), second);
}

TEST(SweepResumeTest, TheReasonOfARerunNamesTheRunAndBothHashes) {
  sweep::ResumeCheck check;
  check.state = sweep::RunState::kChanged;
  check.recorded_hash = std::string(64, 'a');
  check.expected_hash = "0123456789abcdef" + std::string(48, 'f');
  const fs::path dir = "sweeps/main/runs/mapping/H3/dcada/clean/seed0";
  EXPECT_EQ(sweep::RerunReason(dir, check),
            "sweeps/main/runs/mapping/H3/dcada/clean/seed0: config changed (hash aaaaaaaaaaaa -> "
            "0123456789ab), re-running");
  check.state = sweep::RunState::kNoConfigHash;
  check.recorded_hash.clear();
  EXPECT_EQ(sweep::RerunReason(dir, check),
            "sweeps/main/runs/mapping/H3/dcada/clean/seed0: no config hash (a summary written "
            "before runs recorded one), re-running");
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
