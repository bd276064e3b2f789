// `dcada run` as a library call: flags, config file, result directory, stdout line
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/cli/commands.h"
#include "tests/config/temp_dir.h"

namespace dcada::cli {
namespace {

using config::test::TempDir;

TEST(RunCommandTest, WritesResultsAndPrintsTheSummary) {
  TempDir tmp;
  const auto cfg = tmp.Write("short.pbtxt", "env_params { common { horizon: 100 } }\n");
  RunOptions opts;
  opts.experiment.config_file = cfg.string();
  opts.experiment.env = "mapping";
  opts.experiment.level = "H2";
  opts.experiment.seed = 3;
  opts.method = "dcada";
  opts.ablation = "m4";
  opts.budget = 850;
  opts.out = (tmp.path() / "out").string();
  opts.progress_seconds = 0.0;
  opts.command_line = "dcada run --env mapping";
  std::ostringstream out;
  ASSERT_EQ(RunRun(opts, out), 0);
  const nlohmann::json line = nlohmann::json::parse(out.str());
  EXPECT_EQ(line["env"], "mapping");
  EXPECT_EQ(line["level"], "H2");
  EXPECT_EQ(line["ablation"], "m4");
  EXPECT_EQ(line["seed"], 3);
  EXPECT_EQ(line["steps_used"], 850);
  EXPECT_EQ(line["short_rollout_steps"], 25);
  // one round of M = 4: 4 x 5 x 25 evaluation steps after three episodes
  EXPECT_EQ(line["steps_by_purpose"]["evaluation"], 500);
  std::ifstream summary(tmp.path() / "out" / "summary.json");
  ASSERT_TRUE(summary.good());
  const nlohmann::json file = nlohmann::json::parse(summary);
  EXPECT_EQ(file["steps_used"], 850);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "episodes.jsonl"));
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "metadata.json"));
}

TEST(RunCommandTest, RejectsBadFlags) {
  TempDir tmp;
  RunOptions opts;
  opts.out = (tmp.path() / "out").string();
  opts.method = "shared";
  opts.ablation = "m4";  // an ablation of dcada
  std::ostringstream out;
  EXPECT_ANY_THROW(RunRun(opts, out));
  opts.ablation.clear();
  opts.out.clear();
  EXPECT_THROW(RunRun(opts, out), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "out"));
}

}  // namespace
}  // namespace dcada::cli
