// bad configs: each error names the file, line and column, the field and the allowed values
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "common/config/embedded_files.h"
#include "common/config/experiment.h"
#include "common/config/tables.h"
#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

using test::ConfigErrorOf;

class ConfigErrors : public ::testing::Test {
 protected:
  // the error of loading text as the user's experiment file
  std::string ErrorOfFile(const std::string& text, const Overrides& flags = {}) {
    dir_.Write("x.pbtxt", text);
    return ConfigErrorOf([&] { LoadExperiment(file_, flags); });
  }
  // the user's file as error messages name it
  std::string File() const { return file_.string(); }

  test::TempDir dir_;
  std::filesystem::path file_ = dir_.path() / "x.pbtxt";
};

TEST_F(ConfigErrors, SyntaxErrorKeepsLineAndColumn) {
  EXPECT_EQ(ErrorOfFile("env: \"mapping\"\n"
                        "level: \"H1\"\n"
                        "seed 5\n"),
            File() + ":3:6: Expected \":\", found \"5\".");
  EXPECT_EQ(ErrorOfFile("env: \"mapping\"\n"
                        "  sed: 5\n"),
            File() +
                ":2:6: Message type \"dcada.schema.ExperimentConfig\" has no field named "
                "\"sed\".");
}

TEST_F(ConfigErrors, OutOfRangeNamesLineAndRange) {
  EXPECT_EQ(ErrorOfFile("# a comment\n"
                        "env: \"mapping\"\n"
                        "level: \"H1\"\n"
                        "seed: 1\n"
                        "\n"
                        "method {\n"
                        "  candidates: 0\n"
                        "}\n"),
            File() + ":7:3: field 'method.candidates': 0 is out of range; allowed 1..1024");
  EXPECT_EQ(ErrorOfFile("env_params {\n"
                        "  common { dt: 0 }\n"
                        "}\n"),
            File() + ":2:12: field 'env_params.common.dt': 0 is out of range; allowed (0, 10]");
  EXPECT_EQ(ErrorOfFile("stress_params { dropout_prob: 1.5 }\n"),
            File() +
                ":1:17: field 'stress_params.dropout_prob': 1.5 is out of range; allowed "
                "[0, 1]");
}

TEST_F(ConfigErrors, UnknownNameListsTheAllowedOnes) {
  EXPECT_EQ(ErrorOfFile("seed: 1\n"
                        "env: \"mapp\"\n"),
            File() +
                ":2:1: field 'env': unknown value 'mapp'; allowed: warehouse, "
                "search_rescue, mapping");
  EXPECT_EQ(ErrorOfFile("method { name: \"dcda\" }\n"),
            File() +
                ":1:10: field 'method.name': unknown value 'dcda'; allowed: dcada, "
                "random_perturb, obs_norm, local_ft, shared");
}

TEST_F(ConfigErrors, FlagErrorsNameTheFlag) {
  Overrides level;
  level.level = "H9";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, level); }),
            "--level: unknown value 'H9'; allowed: H0, H1, H2, H3");
  Overrides budget;
  budget.budget = 0;
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, budget); }),
            "--budget: 0 is out of range; allowed 1..1000000000000");
  Overrides batch;
  batch.max_batch = 17;
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, batch); }),
            "--max-batch: 17 is out of range; allowed 1..16");
  EXPECT_EQ(ErrorOfFile("max_batch: 0\n"),
            File() + ":1:1: field 'max_batch': 0 is out of range; allowed 1..16");
  Overrides ablation;
  ablation.method = "shared";
  ablation.ablation = "m4";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(std::nullopt, ablation); }),
            "--ablation: ablation 'm4' applies to method 'dcada', not 'shared'");
  // a flag wins over the file, so the flag's value is the one named
  EXPECT_EQ(ErrorOfFile("env: \"warehouse\"\n",
                        [] {
                          Overrides o;
                          o.env = "maze";
                          return o;
                        }()),
            "--env: unknown value 'maze'; allowed: warehouse, search_rescue, mapping");
}

TEST_F(ConfigErrors, MissingEnvFieldIsNamed) {
  const auto file = dir_.Write("mapping.pbtxt",
                               "common {\n"
                               "  horizon: 500 dt: 0.1 max_speed: 1 robot_radius: 0.25\n"
                               "  collision_radius: 0.5 depth_range: 8 lidar_noise_std: 0\n"
                               "  depth_noise_std: 0 rgb_noise_std: 0 lidar_sees_robots: true\n"
                               "  action_frame: 'robot' heading_min_speed: 0 move_radius: 0\n"
                               "  observed_velocity: 'applied' lidar_target_radius: 0\n"
                               "  time_feature: 'remaining'\n"
                               "}\n"
                               "mapping {\n"
                               "  world_size: 20\n"
                               "  sensing_radius: 2\n"
                               "}\n");
  EXPECT_EQ(ConfigErrorOf([&] { LoadEnvParamsFile(file, sim::EnvKind::kMapping); }),
            file.string() + ":9:1: field 'mapping.cell_size': required field is missing");
  const auto no_common = dir_.Write("empty.pbtxt", "# nothing\n");
  EXPECT_EQ(ConfigErrorOf([&] { LoadEnvParamsFile(no_common, sim::EnvKind::kMapping); }),
            no_common.string() + ": field 'common.horizon': required field is missing");
}

TEST_F(ConfigErrors, WrongRobotCount) {
  EXPECT_EQ(ErrorOfFile("level: \"custom\"\n"
                        "robots { has_lidar: false has_rgb: true has_depth: true fov_deg: 60 }\n"
                        "robots { has_lidar: false has_rgb: true has_depth: true fov_deg: 60 }\n"
                        "robots { has_lidar: false has_rgb: true has_depth: true fov_deg: 60 }\n"),
            File() + ":2:1: field 'robots': 3 robots given; exactly 4 required");
}

TEST_F(ConfigErrors, RobotSensorsAreChecked) {
  const std::string good =
      "robots { has_lidar: false has_rgb: true has_depth: true fov_deg: 60 }\n";
  EXPECT_EQ(ErrorOfFile(good +
                        "robots { has_lidar: true lidar_range: 4 lidar_rays: 12 has_rgb: true "
                        "has_depth: true fov_deg: 60 }\n" +
                        good + good),
            File() +
                ":2:41: field 'robots[1].lidar_rays': 12 is not allowed; allowed: 8, 16, "
                "24, 32");
  EXPECT_EQ(ErrorOfFile(good + good + good +
                        "robots { has_lidar: false has_rgb: true has_depth: true fov_deg: 360 }\n"),
            File() + ":4:57: field 'robots[3].fov_deg': 360 is out of range; allowed (0, 360)");
  EXPECT_EQ(ErrorOfFile(good + good + good +
                        "robots { has_lidar: false lidar_range: 5 has_rgb: true has_depth: true "
                        "fov_deg: 60 }\n"),
            File() +
                ":4:27: field 'robots[3].lidar_range': 5 is not allowed when has_lidar is "
                "false; allowed: 0");
}

TEST_F(ConfigErrors, EnvBlocksAndLists) {
  EXPECT_EQ(ErrorOfFile("env: \"mapping\"\n"
                        "env_params { warehouse { world_size: 5 } }\n"),
            File() +
                ":2:14: field 'env_params.warehouse': does not apply to environment "
                "'mapping'");
  EXPECT_EQ(ErrorOfFile("env: \"warehouse\"\n"
                        "env_params { warehouse {\n"
                        "  dropoff_zones { x: 2 y: 2 r: 1 }\n"
                        "  dropoff_zones { x: 18 y: 2 r: 1 }\n"
                        "  dropoff_zones { x: 18 y: 18 r: 1 }\n"
                        "} }\n"),
            File() +
                ":3:3: field 'env_params.warehouse.dropoff_zones': 3 zones given; exactly 2 "
                "required");
  EXPECT_EQ(ErrorOfFile("env_params { mapping { obstacles { x: 19.5 y: 10 r: 1 } } }\n"),
            File() +
                ":1:24: field 'env_params.mapping.obstacles[0]': circle (x, y, r) = (19.5, "
                "10, 1) is not inside the 20 x 20 world");
}

TEST_F(ConfigErrors, CrossFieldErrorPointsAtTheEmbeddedValue) {
  // a smaller world leaves a shipped pillar outside it: the pillar's line is named
  const std::string_view env = *EmbeddedFile("configs/envs/mapping.pbtxt");
  const std::size_t at = env.find("  obstacles { x: 6 y: 10 r: 1.0 }");
  ASSERT_NE(at, std::string_view::npos);
  const auto line =
      1 + std::count(env.begin(), env.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  EXPECT_EQ(ErrorOfFile("env_params { mapping { world_size: 10 } }\n"),
            "configs/envs/mapping.pbtxt (embedded):" + std::to_string(line) +
                ":3: field 'mapping.obstacles[0]': circle (x, y, r) = (6, 10, 1) is not inside "
                "the 10 x 10 world");
}

TEST_F(ConfigErrors, MethodFieldsMustApply) {
  EXPECT_EQ(ErrorOfFile("method {\n"
                        "  name: \"shared\"\n"
                        "  candidates: 3\n"
                        "}\n"),
            File() +
                ":3:3: field 'method.candidates': does not apply to method 'shared'; its "
                "fields: (none)");
  EXPECT_EQ(ErrorOfFile("method { name: \"obs_norm\" ablation: \"long_tc\" }\n"),
            File() +
                ":1:27: field 'method.ablation': ablation 'long_tc' applies to method "
                "'dcada', not 'obs_norm'");
}

TEST_F(ConfigErrors, UnreadableFile) {
  const auto missing = dir_.path() / "missing.pbtxt";
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(missing); }),
            missing.string() + ": cannot read config file: No such file or directory");
  EXPECT_EQ(ConfigErrorOf([&] { LoadExperiment(dir_.path()); }),
            dir_.path().string() + ": cannot read config file: it is a directory");
}

}  // namespace
}  // namespace dcada::config
