// the in-process runner and its result files: schema, atomic order, determinism, threads
#include "common/runtime/run_experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/results/results.h"
#include "tests/config/temp_dir.h"
#include "tests/runtime/runtime_test_util.h"

namespace dcada::runtime {
namespace {

using config::test::TempDir;
using test::SmallExperiment;
using test::TestPolicy;

std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<nlohmann::json> Lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// the summary without its wall-clock fields
nlohmann::json Deterministic(const std::filesystem::path& dir) {
  nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  j.erase("wall_seconds");
  j.erase("steps_per_second");
  return j;
}

TEST(RunExperimentTest, WritesTheResultFilesWithSummaryLast) {
  TempDir tmp;
  const auto dir = tmp.path() / "run";
  std::filesystem::create_directories(dir);
  tmp.Write("run/summary.json", "{\"stale\": true}");
  const config::Experiment e = SmallExperiment("warehouse", "dcada", "none", 4321, 100, 3);
  const nn::Policy policy = TestPolicy(e);
  int calls = 0;
  std::uint64_t last_rollouts = 0;
  RunCallbacks cb;
  cb.on_progress = [&](const RunProgress& p) {
    ++calls;
    // once per delivery that finished rollouts (a batch may finish several at once)
    EXPECT_GT(p.rollouts, last_rollouts);
    last_rollouts = p.rollouts;
    // while the run is going there is metadata but no summary
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
    EXPECT_TRUE(std::filesystem::exists(dir / "metadata.json"));
    EXPECT_LE(p.steps_used, p.budget);
  };
  RunInfo info{"dcada run --test", "random-init(seed=1)", ""};
  const RunSummary s = RunExperiment(e, policy, dir, cb, info);
  EXPECT_GE(calls, 2);
  EXPECT_EQ(last_rollouts, s.rollouts);

  // summary.json: the schema a sweep/report tool reads
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "summary.json"));
  for (const char* key : {"env",
                          "level",
                          "method",
                          "ablation",
                          "stress",
                          "seed",
                          "budget",
                          "steps_used",
                          "steps_by_purpose",
                          "episodes",
                          "truncated_episodes",
                          "mean_reward",
                          "std_reward",
                          "success_rate",
                          "mean_progress",
                          "rollouts",
                          "scalar_feedback_bytes",
                          "published_feedback_bytes",
                          "accepted_updates",
                          "decisions",
                          "wall_seconds",
                          "steps_per_second",
                          "task_metric"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["env"], "warehouse");
  EXPECT_EQ(j["method"], "dcada");
  EXPECT_EQ(j["budget"], 4321);
  EXPECT_EQ(j["steps_used"], 4321);
  const auto& by = j["steps_by_purpose"];
  EXPECT_EQ(by["nominal"].get<int>() + by["evaluation"].get<int>() + by["gradient"].get<int>(),
            4321);
  EXPECT_EQ(j["accepted_updates"].size(), 4U);
  EXPECT_EQ(j["task_metric"]["name"], "delivered");
  EXPECT_EQ(j["task_metric"]["values"].size(), j["episodes"].get<std::size_t>());
  EXPECT_EQ(j["policy"], "random-init(seed=1)");
  EXPECT_EQ(j["config_hash"], results::ConfigHash(e, info));

  // episodes.jsonl: nominal lines, evaluation lines, decision lines
  const auto lines = Lines(ReadFile(dir / "episodes.jsonl"));
  int nominal = 0, evaluation = 0, decisions = 0;
  std::uint64_t steps = 0;
  for (const auto& l : lines) {
    const std::string purpose = l["purpose"];
    if (purpose == "decision") {
      ++decisions;
      EXPECT_TRUE(l.contains("accepted"));
      continue;
    }
    steps += l["steps"].get<std::uint64_t>();
    if (purpose == "nominal") {
      ++nominal;
      for (const char* key : {"episode", "seed", "reward", "success", "progress", "steps",
                              "truncated", "delivered", "picked_up", "collisions"}) {
        EXPECT_TRUE(l.contains(key)) << key;
      }
    } else {
      ++evaluation;
      for (const char* key : {"rollout", "robot", "candidate", "return", "steps", "decision"}) {
        EXPECT_TRUE(l.contains(key)) << key;
      }
    }
  }
  EXPECT_EQ(steps, 4321U);
  EXPECT_EQ(nominal, j["episodes"].get<int>() + j["truncated_episodes"].get<int>());
  EXPECT_EQ(static_cast<std::uint64_t>(nominal + evaluation), s.rollouts);
  EXPECT_GE(decisions, j["decisions"].get<int>());
  // every evaluation return went on the team channel, except the one that ended the run
  const bool last_is_evaluation = lines.back()["purpose"] == "decision";
  EXPECT_EQ(j["scalar_feedback_bytes"], 8 * (evaluation - (last_is_evaluation ? 1 : 0)));
  // the published convention counts 8 bytes for every rollout's return, nominal ones included
  EXPECT_EQ(j["published_feedback_bytes"], 8 * (nominal + evaluation));

  // metadata.json: provenance and the full config, which loads back to the same experiment
  const nlohmann::json meta = nlohmann::json::parse(ReadFile(dir / "metadata.json"));
  for (const char* key : {"timestamp", "host", "platform", "compiler", "libraries", "git_revision",
                          "command_line", "policy", "config_hash", "config"}) {
    EXPECT_TRUE(meta.contains(key)) << key;
  }
  EXPECT_EQ(meta["config_hash"], j["config_hash"]);
  EXPECT_EQ(meta["command_line"], "dcada run --test");
  EXPECT_TRUE(meta["libraries"].contains("eigen"));
  EXPECT_TRUE(meta["libraries"].contains("protobuf"));
  const config::Experiment back =
      config::LoadExperimentText(meta["config"].get<std::string>(), "metadata.json");
  EXPECT_EQ(back, e);
}

TEST(RunExperimentTest, SameSeedIsBitIdenticalAndAnotherSeedDiffers) {
  for (const char* method : {"dcada", "local_ft", "random_perturb", "obs_norm"}) {
    TempDir tmp;
    const config::Experiment e = SmallExperiment("search_rescue", method, "none", 3000, 100, 5);
    const config::Experiment other = SmallExperiment("search_rescue", method, "none", 3000, 100, 6);
    const nn::Policy policy = TestPolicy(e);
    RunExperiment(e, policy, tmp.path() / "a", {}, {});
    RunExperiment(e, policy, tmp.path() / "b", {}, {});
    RunExperiment(other, policy, tmp.path() / "c", {}, {});
    const std::string a = ReadFile(tmp.path() / "a" / "episodes.jsonl");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, ReadFile(tmp.path() / "b" / "episodes.jsonl")) << method;
    EXPECT_EQ(Deterministic(tmp.path() / "a"), Deterministic(tmp.path() / "b")) << method;
    EXPECT_NE(a, ReadFile(tmp.path() / "c" / "episodes.jsonl")) << method;
  }
}

TEST(RunExperimentTest, TwoThreadsGiveTheSerialResults) {
  const config::Experiment e1 = SmallExperiment("mapping", "dcada", "none", 4000, 100, 1);
  const config::Experiment e2 = SmallExperiment("warehouse", "local_ft", "none", 4000, 100, 2);
  const nn::Policy p1 = TestPolicy(e1);
  const nn::Policy p2 = TestPolicy(e2);
  const RunResult s1 = RunInProcess(e1, p1);
  const RunResult s2 = RunInProcess(e2, p2);
  RunResult t1, t2;
  std::thread a([&] { t1 = RunInProcess(e1, p1); });
  std::thread b([&] { t2 = RunInProcess(e2, p2); });
  a.join();
  b.join();
  EXPECT_EQ(results::EpisodesJsonl(e1.env.kind, t1.log),
            results::EpisodesJsonl(e1.env.kind, s1.log));
  EXPECT_EQ(results::EpisodesJsonl(e2.env.kind, t2.log),
            results::EpisodesJsonl(e2.env.kind, s2.log));
  EXPECT_EQ(t1.final_phi, s1.final_phi);
  EXPECT_EQ(t2.final_phi, s2.final_phi);
}

TEST(RunExperimentTest, TheConfigHashCoversTheConfigAndThePolicyContentOnly) {
  const config::Experiment e = SmallExperiment("mapping", "dcada", "none", 4000, 100, 1);
  const RunInfo info{"dcada run --test", "checkpoint /a/mapping.pb", std::string(64, '1')};
  const std::string hash = results::ConfigHash(e, info);
  EXPECT_EQ(hash.size(), 64U);
  EXPECT_EQ(hash, results::ConfigHash(e, info));
  // the canonical text: header, results version, policy content, resolved config
  const std::string text = results::ConfigHashText(e, info);
  EXPECT_EQ(text,
            "dcada.config_hash.v1\nresults_version: " + std::to_string(results::kResultsVersion) +
                "\npolicy: sha256:" + std::string(64, '1') + "\n" + config::ExperimentToText(e));
  // neither the command line nor the checkpoint's path counts, its content does
  EXPECT_EQ(results::ConfigHash(e, {"dcada sweep", "checkpoint /b/mapping.pb", info.policy_sha256}),
            hash);
  EXPECT_NE(results::ConfigHash(e, {"", info.policy_source, std::string(64, '2')}), hash);
  // without a checkpoint, the description of the policy counts
  EXPECT_NE(results::ConfigHash(e, {"", "random-init(seed=1)", ""}),
            results::ConfigHash(e, {"", "random-init(seed=2)", ""}));
  // every field of the resolved config counts
  config::Experiment sigma = e;
  sigma.method.sigma *= 2.0;
  EXPECT_NE(results::ConfigHash(sigma, info), hash);
  config::Experiment horizon = e;
  horizon.env.common.horizon = 101;
  EXPECT_NE(results::ConfigHash(horizon, info), hash);
  config::Experiment batch = e;
  batch.max_batch = 2;
  EXPECT_NE(results::ConfigHash(batch, info), hash);
}

}  // namespace
}  // namespace dcada::runtime
