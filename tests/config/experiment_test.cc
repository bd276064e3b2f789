// experiment resolution: defaults, then the user's file, then flags; field-wise overrides; the
// text form of a resolved experiment reads back to the same experiment
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/embedded_files.h"
#include "common/config/experiment.h"
#include "common/config/tables.h"
#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

using sim::EnvKind;

TEST(ConfigExperiment, DefaultsAreTheEmbeddedDefault) {
  const Experiment e = LoadExperiment(std::nullopt);
  EXPECT_EQ(e.env, LoadEnvParams(EnvKind::kMapping));
  EXPECT_EQ(e.level, "H3");
  EXPECT_EQ(e.sensors, LoadLevel("H3"));
  EXPECT_EQ(e.stress, LoadStress("clean"));
  EXPECT_EQ(e.method, LoadMethod("dcada", "none"));
  EXPECT_EQ(e.seed, 0U);
  EXPECT_EQ(e.budget, 200000U);
  EXPECT_EQ(e.checkpoint, "checkpoints/mapping.pb");
}

TEST(ConfigExperiment, FileBeatsDefault) {
  const test::TempDir dir;
  const auto file = dir.Write("run.pbtxt", R"pb(
    env: "warehouse"
    level: "H1"
    seed: 7
    method { ablation: "m4" }
  )pb");
  const Experiment e = LoadExperiment(file);
  EXPECT_EQ(e.env, LoadEnvParams(EnvKind::kWarehouse));
  EXPECT_EQ(e.level, "H1");
  EXPECT_EQ(e.sensors, LoadLevel("H1"));
  EXPECT_EQ(e.seed, 7U);
  // what the file does not set keeps the default
  EXPECT_EQ(e.budget, 200000U);
  EXPECT_EQ(e.stress.name, "clean");
  EXPECT_EQ(e.method, LoadMethod("dcada", "m4"));
  EXPECT_EQ(e.checkpoint, "checkpoints/warehouse.pb");
}

TEST(ConfigExperiment, FlagBeatsFile) {
  const test::TempDir dir;
  const auto file = dir.Write("run.pbtxt", R"pb(
    env: "warehouse" level: "H1" seed: 7 budget: 1000
  )pb");
  Overrides flags;
  flags.env = "search_rescue";
  flags.level = "H2";
  flags.stress = "delay";
  flags.method = "local_ft";
  flags.seed = 9;
  flags.checkpoint = "/tmp/{env}-policy.pb";
  const Experiment e = LoadExperiment(file, flags);
  EXPECT_EQ(e.env, LoadEnvParams(EnvKind::kSearchRescue));
  EXPECT_EQ(e.level, "H2");
  EXPECT_EQ(e.sensors, LoadLevel("H2"));
  EXPECT_EQ(e.stress, LoadStress("delay"));
  EXPECT_EQ(e.method, LoadMethod("local_ft"));
  EXPECT_EQ(e.seed, 9U);
  EXPECT_EQ(e.budget, 1000U);  // set by the file only
  EXPECT_EQ(e.checkpoint, "/tmp/search_rescue-policy.pb");
}

TEST(ConfigExperiment, AblationFlagAndMethodFields) {
  const test::TempDir dir;
  const auto file = dir.Write("run.pbtxt", R"pb(
    method { sigma: 0.2 eval_seeds: 3 }
  )pb");
  Overrides flags;
  flags.ablation = "no_crn";
  const Experiment e = LoadExperiment(file, flags);
  MethodParams expected = LoadMethod("dcada", "no_crn");
  expected.sigma = 0.2;
  expected.eval_seeds = 3;
  EXPECT_EQ(e.method, expected);
  EXPECT_FALSE(e.method.crn);
}

TEST(ConfigExperiment, EnvParamsOverrideFieldWise) {
  constexpr std::string_view kText = R"pb(
    env_params {
      common { horizon: 300 dt: 0.05 }
      mapping { cell_size: 1.0 }
    }
  )pb";
  const Experiment e = LoadExperimentText(kText, "inline");
  sim::EnvParams expected = LoadEnvParams(EnvKind::kMapping);
  expected.common.horizon = 300;
  expected.common.dt = 0.05;
  expected.mapping.cell_size = 1.0;
  EXPECT_EQ(e.env, expected);
  EXPECT_EQ(e.env.mapping.obstacles.size(), 6U);  // untouched list kept
}

TEST(ConfigExperiment, EnvParamsListReplacesTheList) {
  constexpr std::string_view kText = R"pb(
    env_params { mapping { obstacles { x: 5 y: 5 r: 1 } } }
  )pb";
  const Experiment e = LoadExperimentText(kText, "inline");
  EXPECT_EQ(e.env.mapping.obstacles, (std::vector<sim::Circle>{{5, 5, 1}}));
  EXPECT_EQ(e.env.mapping.world_size, 20.0);
}

TEST(ConfigExperiment, RobotsReplaceTheLevel) {
  constexpr std::string_view kText = R"pb(
    level: "my_team"
    robots {
      has_lidar: true
      lidar_range: 7
      lidar_rays: 24
      has_rgb: false
      has_depth: true
      fov_deg: 90
    }
    robots { has_lidar: false has_rgb: true has_depth: false fov_deg: 45 }
    robots {
      has_lidar: true
      lidar_range: 2
      lidar_rays: 8
      has_rgb: true
      has_depth: true
      fov_deg: 60
    }
    robots {
      has_lidar: false
      lidar_range: 0
      lidar_rays: 0
      has_rgb: false
      has_depth: false
      fov_deg: 120
    }
  )pb";
  const Experiment e = LoadExperimentText(kText, "inline");
  const sim::TeamSensors expected = {sim::SensorSuite{true, 7, 24, false, true, 90},
                                     sim::SensorSuite{false, 0, 0, true, false, 45},
                                     sim::SensorSuite{true, 2, 8, true, true, 60},
                                     sim::SensorSuite{false, 0, 0, false, false, 120}};
  EXPECT_EQ(e.sensors, expected);
  EXPECT_EQ(e.level, "my_team");
}

TEST(ConfigExperiment, StressParamsOverrideMagnitudes) {
  constexpr std::string_view kText = R"pb(
    stress: "combined"
    stress_params { delay_steps: 3 }
  )pb";
  const Experiment e = LoadExperimentText(kText, "inline");
  EXPECT_EQ(e.stress, (sim::StressParams{"combined", 0.02, 0.05, 3}));
}

TEST(ConfigExperiment, ExampleFileShowsEveryOverride) {
  const Experiment e = LoadExperiment(std::filesystem::path(DCADA_SOURCE_DIR) /
                                      "configs/experiments/custom_team.pbtxt");
  EXPECT_EQ(e.env.kind, EnvKind::kSearchRescue);
  EXPECT_EQ(e.env.common.horizon, 400);
  EXPECT_EQ(e.env.search_rescue.num_victims, 8);
  EXPECT_EQ(e.env.search_rescue.success_rescued, 3);
  EXPECT_EQ(e.level, "custom");
  EXPECT_EQ(e.sensors[2], (sim::SensorSuite{false, 0, 0, true, true, 60}));
  EXPECT_EQ(e.method.candidates, 4);
  EXPECT_EQ(e.method.sigma, 0.1);
  EXPECT_EQ(e.stress, (sim::StressParams{"noise", 0.02, 0.0, 0}));
  EXPECT_EQ(e.seed, 3U);
}

TEST(ConfigExperiment, WorldPresetChoosesTheParametersAndTheCheckpoint) {
  Overrides paper;
  paper.world = "paper";
  const Experiment e = LoadExperiment(std::nullopt, paper);
  EXPECT_EQ(e.env, LoadEnvParams(EnvKind::kMapping, "paper"));
  EXPECT_EQ(e.env.world, "paper");
  EXPECT_EQ(e.checkpoint, "checkpoints/paper/mapping.pb");
  EXPECT_NE(ExperimentToText(e).find("world: \"paper\""), std::string::npos);
  EXPECT_EQ(ExperimentToText(LoadExperiment(std::nullopt)).find("world:"), std::string::npos);
  // a checkpoint named by a file or a flag is kept; env_params still override field-wise
  const Experiment named =
      LoadExperimentText(R"pb(world: "paper"
                              checkpoint: "my/{env}.pb"
                              env_params { mapping { num_random_obstacles: 3 } })pb",
                         "named");
  EXPECT_EQ(named.checkpoint, "my/mapping.pb");
  EXPECT_EQ(named.env.mapping.num_random_obstacles, 3);
  EXPECT_EQ(named.env.mapping.cell_size, 1.0);
  Overrides bad;
  bad.world = "published";
  EXPECT_EQ(test::ConfigErrorOf([&] { LoadExperiment(std::nullopt, bad); }),
            "--world: unknown value 'published'; allowed: default, paper");
}

TEST(ConfigExperiment, TextRoundTrip) {
  Overrides flags;
  flags.method = "local_ft";
  flags.env = "warehouse";
  flags.budget = 12345;
  flags.seed = 0xFFFFFFFFFFFFFFFFULL;
  const std::vector<Experiment> experiments = {
      LoadExperiment(std::nullopt),
      LoadExperiment(std::nullopt, flags),
      LoadExperimentText(*EmbeddedFile("configs/experiments/custom_team.pbtxt"), "custom"),
      LoadExperimentText(R"pb(env_params { common { dt: 0.123456789012345 } })pb", "inline"),
      LoadExperimentText(R"pb(world: "paper" env: "search_rescue")pb", "paper"),
  };
  for (const Experiment& e : experiments) {
    const std::string text = ExperimentToText(e);
    const Experiment back = LoadExperimentText(text, "round trip");
    EXPECT_EQ(back, e) << text;
    EXPECT_EQ(ExperimentToText(back), text);
  }
}

}  // namespace
}  // namespace dcada::config
