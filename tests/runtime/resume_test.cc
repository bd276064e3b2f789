// the run journal in process: a run stopped at any point and resumed from its newest
// checkpoint ends with files identical to an undisturbed run's, for every method; a damaged
// robot checkpoint or a foreign journal is an error naming it (docs/FAULTS.md)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/core/journal_paths.h"
#include "common/results/journal.h"
#include "common/runtime/run_experiment.h"
#include "tests/config/temp_dir.h"
#include "tests/runtime/runtime_test_util.h"

namespace dcada::runtime {
namespace {

namespace fs = std::filesystem;
using config::test::TempDir;
using test::SmallExperiment;
using test::TestPolicy;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Deterministic(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  j.erase("wall_seconds");
  j.erase("steps_per_second");
  return j.dump();
}

struct Case {
  const char* env;
  const char* method;
  const char* ablation;
};

class ResumeTest : public ::testing::TestWithParam<Case> {};

// runs e with its journal into dir and stops it after `after` rollouts
void RunAndStopAfter(const config::Experiment& e, const nn::Policy& policy, const fs::path& dir,
                     int after) {
  RunCallbacks stop;
  int rollouts = 0;
  stop.on_progress = [&](const RunProgress& p) { rollouts = static_cast<int>(p.rollouts); };
  stop.stop_requested = [&] { return rollouts >= after; };
  JournalOptions write;
  write.write = true;
  EXPECT_THROW(RunExperiment(e, policy, dir, stop, {}, write), RunInterrupted);
}

config::Experiment Experiment(const Case& c) {
  config::Experiment e = SmallExperiment(c.env, c.method, c.ablation, 9000, 60, 7);
  e.checkpoint_episodes = 2;
  return e;
}

TEST_P(ResumeTest, StoppedAnywhereAndResumedEndsIdentical) {
  const config::Experiment e = Experiment(GetParam());
  const nn::Policy policy = TestPolicy(e);
  TempDir tmp;
  JournalOptions write;
  write.write = true;
  const fs::path whole = tmp.path() / "whole";
  RunExperiment(e, policy, whole, {}, {}, write);
  const std::string episodes = ReadFile(whole / "episodes.jsonl");
  ASSERT_FALSE(episodes.empty());
  // the growing file is the file of the end
  const results::ResumePoint end = results::FindResumePoint(whole, 4);
  ASSERT_GE(end.at.record.index, 3U) << "too few checkpoints to test";
  EXPECT_EQ(episodes.substr(0, end.at.episodes_bytes),
            ReadFile(whole / "episodes.jsonl").substr(0, end.at.episodes_bytes));

  // stop after k rollouts (several points: before the first checkpoint, between, late), twice
  for (const int stop_at : {1, 9, 23, 40}) {
    SCOPED_TRACE("stopped after rollout " + std::to_string(stop_at));
    const fs::path dir = tmp.path() / ("stopped" + std::to_string(stop_at));
    RunAndStopAfter(e, policy, dir, stop_at);
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    // a second stop, later, from the resumed run
    RunCallbacks again;
    int more = 0;
    again.on_progress = [&](const RunProgress&) { ++more; };
    again.stop_requested = [&] { return more >= 15; };
    JournalOptions resume;
    resume.resume = true;
    try {
      RunExperiment(e, policy, dir, again, {}, resume);
    } catch (const RunInterrupted&) {
    }
    RunExperiment(e, policy, dir, {}, {}, resume);
    EXPECT_EQ(ReadFile(dir / "episodes.jsonl"), episodes);
    EXPECT_EQ(Deterministic(dir), Deterministic(whole));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Methods, ResumeTest,
    ::testing::Values(Case{"mapping", "dcada", "none"}, Case{"warehouse", "dcada", "m4"},
                      Case{"search_rescue", "random_perturb", "none"},
                      Case{"mapping", "obs_norm", "none"}, Case{"warehouse", "local_ft", "none"},
                      Case{"mapping", "shared", "none"}),
    [](const ::testing::TestParamInfo<Case>& p) {
      return std::string(p.param.env) + "_" + p.param.method + "_" + p.param.ablation;
    });

TEST(ResumeErrors, ADamagedRobotCheckpointIsNamed) {
  const config::Experiment e = Experiment({"mapping", "dcada", "none"});
  const nn::Policy policy = TestPolicy(e);
  TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  RunAndStopAfter(e, policy, dir, 30);
  const results::ResumePoint p = results::FindResumePoint(dir, 4);
  ASSERT_GT(p.at.record.index, 0U);
  const fs::path file = core::RobotCheckpointFile(dir, 2, p.at.record.index);
  std::string bytes = ReadFile(file);
  bytes[bytes.size() / 2] ^= 0x10;  // one flipped bit
  std::ofstream(file, std::ios::binary) << bytes;
  JournalOptions resume;
  resume.resume = true;
  try {
    RunExperiment(e, policy, dir, {}, {}, resume);
    FAIL() << "a damaged checkpoint was restored";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(file.string()), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("checksum"), std::string::npos) << err.what();
  }
}

TEST(ResumeErrors, AnotherRunsJournalIsRefused) {
  // the journal of seed 7 resumed as seed 8: the robots' states say so
  const config::Experiment e = Experiment({"mapping", "dcada", "none"});
  config::Experiment other = e;
  other.seed = 8;
  const nn::Policy policy = TestPolicy(e);
  TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  RunAndStopAfter(e, policy, dir, 30);
  JournalOptions resume;
  resume.resume = true;
  try {
    RunExperiment(other, policy, dir, {}, {}, resume);
    FAIL() << "another run's journal was used";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("seed 7"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace dcada::runtime
