// the run journal in process: a run stopped at any point and resumed from its newest
// checkpoint ends with files identical to an undisturbed run's, for every method; a damaged
// robot checkpoint, a foreign journal or one of an older build is an error naming it
// (docs/FAULTS.md)
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "common/core/bytes.h"
#include "common/core/journal_paths.h"
#include "common/results/journal.h"
#include "common/results/results.h"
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

// resumes e from dir and returns the error's text (empty when it resumed)
std::string ResumeError(const config::Experiment& e, const nn::Policy& policy,
                        const fs::path& dir) {
  JournalOptions resume;
  resume.resume = true;
  try {
    RunExperiment(e, policy, dir, {}, {}, resume);
  } catch (const std::runtime_error& err) {
    return err.what();
  }
  return "";
}

// a dcada run stopped after 30 rollouts, robot `robot`'s newest checkpoint file rewritten by
// `alter`, then resumed: the error's text, and the file in `*file`
std::string ResumeWithAlteredRobotCheckpoint(int robot,
                                             const std::function<std::string(std::string)>& alter,
                                             fs::path* file) {
  const config::Experiment e = Experiment({"mapping", "dcada", "none"});
  const nn::Policy policy = TestPolicy(e);
  TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  RunAndStopAfter(e, policy, dir, 30);
  const results::ResumePoint p = results::FindResumePoint(dir, 4);
  EXPECT_GT(p.at.record.index, 0U);
  *file = core::RobotCheckpointFile(dir, robot, p.at.record.index);
  const std::string altered = alter(ReadFile(*file));
  std::ofstream(*file, std::ios::binary) << altered;
  return ResumeError(e, policy, dir);
}

TEST(ResumeErrors, ADamagedRobotCheckpointIsNamed) {
  fs::path file;
  const std::string what = ResumeWithAlteredRobotCheckpoint(
      2,
      [](std::string bytes) {
        bytes[bytes.size() / 2] ^= 0x10;  // one flipped bit
        return bytes;
      },
      &file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("checksum"), std::string::npos) << what;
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

TEST(ResumeErrors, AJournalOfAnotherResultsVersionIsRefused) {
  // checkpoints.jsonl as a build of results version 1 wrote it: no results_version field
  const config::Experiment e = Experiment({"mapping", "shared", "none"});
  const nn::Policy policy = TestPolicy(e);
  TempDir tmp;
  const fs::path dir = tmp.path() / "run";
  RunAndStopAfter(e, policy, dir, 30);
  const fs::path file = core::JournalDir(dir) / "checkpoints.jsonl";
  std::istringstream lines(ReadFile(file));
  std::string old;
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(line);
    ASSERT_EQ(j.at("results_version"), results::kResultsVersion);
    j.erase("results_version");
    old.append(j.dump()).append("\n");
  }
  ASSERT_GT(n, 0);
  std::ofstream(file, std::ios::binary) << old;
  const std::string what = ResumeError(e, policy, dir);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("results version 1, this build is version " +
                      std::to_string(results::kResultsVersion)),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("cannot be resumed"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(ResumeErrors, ARobotCheckpointOfTheOlderFormatIsRefused) {
  // a robot state of format 1 (the transform with LayerNorm gain and bias), checksum intact
  fs::path file;
  const std::string what = ResumeWithAlteredRobotCheckpoint(
      1,
      [](const std::string& record) {
        std::string payload = record.substr(0, record.size() - sizeof(std::uint64_t));
        const std::uint64_t v1 = 0x3153524144414344ULL;  // "DCADARS1"
        std::memcpy(payload.data(), &v1, sizeof v1);
        const std::uint64_t sum = core::Fnv1a64(payload);
        payload.append(reinterpret_cast<const char*>(&sum), sizeof sum);
        return payload;
      },
      &file);
  EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  EXPECT_NE(what.find("older build (format 1"), std::string::npos) << what;
}

}  // namespace
}  // namespace dcada::runtime
