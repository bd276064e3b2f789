// the embedded tables: every file loads and validates, and the values are the documented ones
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "common/config/config_error.h"
#include "common/config/embedded_files.h"
#include "common/config/experiment.h"
#include "common/config/tables.h"
#include "tests/config/temp_dir.h"

namespace dcada::config {
namespace {

using sim::EnvKind;
using sim::SensorSuite;

TEST(ConfigTables, EveryConfigIsEmbedded) {
  const std::vector<std::string_view> expected = {"configs/envs/warehouse.pbtxt",
                                                  "configs/envs/search_rescue.pbtxt",
                                                  "configs/envs/mapping.pbtxt",
                                                  "configs/envs/paper/warehouse.pbtxt",
                                                  "configs/envs/paper/search_rescue.pbtxt",
                                                  "configs/envs/paper/mapping.pbtxt",
                                                  "configs/heterogeneity.pbtxt",
                                                  "configs/stress.pbtxt",
                                                  "configs/methods.pbtxt",
                                                  "configs/experiments/default.pbtxt",
                                                  "configs/experiments/custom_team.pbtxt",
                                                  "configs/transport/qos.pbtxt",
                                                  "configs/transport/loopback.xml",
                                                  "configs/transport/lossy_1.xml",
                                                  "configs/transport/lossy_5.xml",
                                                  "configs/transport/lossy_20.xml",
                                                  "configs/transport/udp.xml"};
  EXPECT_EQ(EmbeddedFileNames(), expected);
  for (const std::string_view name : expected) {
    ASSERT_TRUE(EmbeddedFile(name).has_value()) << name;
    EXPECT_FALSE(EmbeddedFile(name)->empty()) << name;
  }
  EXPECT_FALSE(EmbeddedFile("configs/nope.pbtxt").has_value());
}

TEST(ConfigTables, EveryEmbeddedConfigLoadsAndValidates) {
  for (const EnvKind kind : {EnvKind::kWarehouse, EnvKind::kSearchRescue, EnvKind::kMapping}) {
    EXPECT_EQ(LoadEnvParams(kind).kind, kind);
  }
  EXPECT_EQ(EnvNames(), (std::vector<std::string>{"warehouse", "search_rescue", "mapping"}));
  EXPECT_EQ(LevelNames(), (std::vector<std::string>{"H0", "H1", "H2", "H3"}));
  EXPECT_EQ(StressNames(),
            (std::vector<std::string>{"clean", "noise", "dropout", "delay", "combined"}));
  EXPECT_EQ(MethodNames(), (std::vector<std::string>{"dcada", "random_perturb", "obs_norm",
                                                     "local_ft", "shared"}));
  EXPECT_EQ(AblationNames(), (std::vector<std::string>{"none", "no_crn", "m1", "m4", "always_best",
                                                       "short_tc", "long_tc"}));
  for (const std::string& level : LevelNames()) EXPECT_NO_THROW(LoadLevel(level)) << level;
  for (const std::string& stress : StressNames()) {
    EXPECT_EQ(LoadStress(stress).name, stress);
  }
  for (const std::string& method : MethodNames()) {
    EXPECT_EQ(MethodName(LoadMethod(method).kind), method);
  }
  for (const std::string& ablation : AblationNames()) {
    EXPECT_EQ(LoadMethod("dcada", ablation).ablation, ablation);
  }
  for (const char* name :
       {"configs/experiments/default.pbtxt", "configs/experiments/custom_team.pbtxt"}) {
    EXPECT_NO_THROW(LoadExperimentText(*EmbeddedFile(name), name)) << name;
  }
}

TEST(ConfigTables, MethodNamesParseOnceIntoTheEnum) {
  for (const std::string& name : MethodNames()) {
    const std::optional<Method> m = ParseMethod(name);
    ASSERT_TRUE(m.has_value()) << name;
    EXPECT_EQ(MethodName(*m), name);
  }
  EXPECT_EQ(ParseMethod("dcada"), Method::kDcada);
  EXPECT_EQ(ParseMethod("local_ft"), Method::kLocalFt);
  EXPECT_EQ(ParseMethod("gradient_descent"), std::nullopt);
  EXPECT_EQ(ParseMethod("DCADA"), std::nullopt);
  EXPECT_EQ(LoadMethod("random_perturb").kind, Method::kRandomPerturb);
}

TEST(ConfigTables, EnvParamsAreTheChosenValues) {
  sim::CommonParams common;
  common.horizon = 500;
  common.dt = 0.1;
  common.max_speed = 1.0;
  common.robot_radius = 0.25;
  common.collision_radius = 0.5;
  common.depth_range = 8.0;
  common.lidar_noise_std = 0.01;
  common.depth_noise_std = 0.01;
  common.rgb_noise_std = 0.005;
  common.lidar_sees_robots = true;
  common.action_frame = sim::ActionFrame::kRobot;
  common.heading_min_speed = 1e-6;
  common.move_radius = 0.25;
  common.observed_velocity = sim::ObservedVelocity::kApplied;
  common.lidar_target_radius = 0.0;
  common.time_feature = sim::TimeFeature::kRemaining;

  sim::EnvParams warehouse;
  warehouse.kind = EnvKind::kWarehouse;
  warehouse.common = common;
  auto& w = warehouse.warehouse;
  w.world_size = 20;
  w.shelves = {{7.5, 7.5, 1.0},   {12.5, 7.5, 1.0}, {7.5, 12.5, 1.0},
               {12.5, 12.5, 1.0}, {10, 3, 0.8},     {10, 17, 0.8}};
  w.dropoff_zones = {{1.5, 10, 1.5}, {18.5, 10, 1.5}};
  w.num_packages = 2;
  w.pickup_radius = 0.6;
  w.package_radius = 0.15;
  w.spawn_jitter = 1.5;
  w.success_delivered = 2;
  w.goal_summary_radius = 30.0;
  w.extra = sim::WarehouseExtra::kGoalSummary;
  w.package_area_margin = 1.0;
  w.package_clearance = 0.5;
  w.packages_avoid_zones = true;
  w.packages_avoid_robots = true;
  EXPECT_EQ(LoadEnvParams(EnvKind::kWarehouse), warehouse);

  sim::EnvParams rescue;
  rescue.kind = EnvKind::kSearchRescue;
  rescue.common = common;
  auto& s = rescue.search_rescue;
  s.world_size = 30;
  s.num_debris = 12;
  s.debris_min_radius = 0.5;
  s.debris_max_radius = 1.2;
  s.num_victims = 6;
  s.detection_radius = 3.0;
  s.rescue_radius = 1.0;
  s.health_initial = 1.0;
  s.health_decay = 0.001;
  s.coverage_cell = 3.0;
  s.spawn_spacing = 1.5;
  s.spawn_jitter = 0.3;
  s.clear_radius = 3.0;
  s.success_rescued = 2;
  s.spawn = sim::Spawn::kCentre;
  s.debris_area_margin = 0.0;
  s.debris_disjoint = true;
  s.victim_area_margin = 1.0;
  s.victim_clearance = 0.5;
  EXPECT_EQ(LoadEnvParams(EnvKind::kSearchRescue), rescue);

  sim::EnvParams mapping;
  mapping.kind = EnvKind::kMapping;
  mapping.common = common;
  auto& m = mapping.mapping;
  m.world_size = 20;
  m.cell_size = 0.5;
  m.sensing_radius = 1.5;
  m.obstacles = {{6, 10, 1.0},    {14, 10, 1.0}, {10, 4.5, 1.0},
                 {10, 15.5, 1.0}, {4, 16, 0.8},  {16, 4, 0.8}};
  m.spawn_spacing = 1.5;
  m.spawn_jitter = 0.3;
  m.success_coverage = 0.75;
  m.spawn = sim::Spawn::kCentre;
  m.explore_block = false;
  m.coverage_counts_obstacle_cells = false;
  m.rgb_sees_teammates = true;
  EXPECT_EQ(LoadEnvParams(EnvKind::kMapping), mapping);
}

// the paper preset (configs/envs/paper/): the published values of ../shared/PAPER-WORLDS.md
TEST(ConfigTables, PaperWorldsAreThePublishedValues) {
  const sim::EnvParams w = LoadEnvParams(EnvKind::kWarehouse, "paper");
  EXPECT_EQ(w.world, "paper");
  EXPECT_EQ(w.common.action_frame, sim::ActionFrame::kWorld);
  EXPECT_EQ(w.common.heading_min_speed, 0.01);
  EXPECT_EQ(w.common.move_radius, 0.0);
  EXPECT_EQ(w.common.observed_velocity, sim::ObservedVelocity::kCommanded);
  EXPECT_EQ(w.common.lidar_target_radius, 0.35);
  EXPECT_EQ(w.common.time_feature, sim::TimeFeature::kElapsed);
  const std::vector<sim::Circle> shelves = {{5, 5, 1.0},   {5, 15, 1.0}, {15, 5, 1.0},
                                            {15, 15, 1.0}, {10, 8, 1.0}, {10, 12, 1.0}};
  EXPECT_EQ(w.warehouse.shelves, shelves);
  const std::vector<sim::Circle> zones = {{2, 10, 2.0}, {18, 10, 2.0}};
  EXPECT_EQ(w.warehouse.dropoff_zones, zones);
  EXPECT_EQ(w.warehouse.num_packages, 8);
  EXPECT_EQ(w.warehouse.pickup_radius, 1.0);
  EXPECT_EQ(w.warehouse.spawn_jitter, 2.0);
  EXPECT_EQ(w.warehouse.extra, sim::WarehouseExtra::kZoneVectors);
  // a package's centre at least 2.0 from a shelf's: package radius + clearance + shelf radius
  EXPECT_DOUBLE_EQ(w.warehouse.package_radius + w.warehouse.package_clearance + 1.0, 2.0);

  const sim::EnvParams s = LoadEnvParams(EnvKind::kSearchRescue, "paper");
  EXPECT_EQ(s.search_rescue.num_debris, 15);
  EXPECT_EQ(s.search_rescue.debris_max_radius, 1.5);
  EXPECT_EQ(s.search_rescue.debris_area_margin, 3.0);
  EXPECT_FALSE(s.search_rescue.debris_disjoint);
  EXPECT_EQ(s.search_rescue.health_initial, 100.0);
  EXPECT_EQ(s.search_rescue.health_decay, 0.1);
  EXPECT_EQ(s.search_rescue.spawn, sim::Spawn::kQuadrant);

  const sim::EnvParams m = LoadEnvParams(EnvKind::kMapping, "paper");
  EXPECT_EQ(m.mapping.cell_size, 1.0);
  EXPECT_EQ(m.mapping.sensing_radius, 3.0);
  EXPECT_TRUE(m.mapping.explore_block);
  EXPECT_TRUE(m.mapping.coverage_counts_obstacle_cells);
  EXPECT_EQ(m.mapping.num_random_obstacles, 10);
  EXPECT_EQ(m.mapping.num_points_of_interest, 8);
  EXPECT_TRUE(m.mapping.obstacles.empty());
  EXPECT_FALSE(m.mapping.rgb_sees_teammates);

  EXPECT_EQ(test::ConfigErrorOf([] { LoadEnvParams(EnvKind::kMapping, "published"); }),
            "unknown world 'published'; allowed: default, paper");
}

// one row of docs/SIMULATOR.md §Heterogeneity: LiDAR (range, rays) or none, then RGB, depth, FOV
SensorSuite Lidar(double range, int rays, bool rgb, bool depth, double fov) {
  return SensorSuite{true, range, rays, rgb, depth, fov};
}
SensorSuite NoLidar(bool rgb, bool depth, double fov) {
  return SensorSuite{false, 0.0, 0, rgb, depth, fov};
}

TEST(ConfigTables, HeterogeneityTableIsSpecSection2) {
  const std::vector<std::pair<std::string, sim::TeamSensors>> spec = {
      {"H0",
       {Lidar(5.0, 16, true, true, 60), Lidar(5.0, 16, true, true, 60),
        Lidar(5.0, 16, true, true, 60), Lidar(5.0, 16, true, true, 60)}},
      {"H1",
       {Lidar(4.0, 16, true, true, 50), Lidar(5.0, 16, false, true, 60),
        Lidar(6.0, 16, true, true, 70), Lidar(4.0, 16, false, true, 80)}},
      {"H2",
       {Lidar(6.0, 16, true, false, 60), Lidar(4.0, 24, false, true, 60), NoLidar(true, true, 60),
        Lidar(5.0, 16, true, true, 60)}},
      {"H3",
       {Lidar(8.0, 32, false, false, 60), NoLidar(true, false, 60), NoLidar(false, true, 60),
        Lidar(3.0, 8, true, true, 60)}},
  };
  for (const auto& [level, expected] : spec) {
    const sim::TeamSensors loaded = LoadLevel(level);
    for (std::size_t r = 0; r < expected.size(); ++r) {
      SCOPED_TRACE(level + " R" + std::to_string(r + 1));
      EXPECT_EQ(loaded[r].has_lidar, expected[r].has_lidar);
      EXPECT_EQ(loaded[r].lidar_range, expected[r].lidar_range);
      EXPECT_EQ(loaded[r].lidar_rays, expected[r].lidar_rays);
      EXPECT_EQ(loaded[r].has_rgb, expected[r].has_rgb);
      EXPECT_EQ(loaded[r].has_depth, expected[r].has_depth);
      EXPECT_EQ(loaded[r].fov_deg, expected[r].fov_deg);
    }
  }
}

TEST(ConfigTables, StressConditions) {
  EXPECT_EQ(LoadStress("clean"), (sim::StressParams{"clean", 0.0, 0.0, 0}));
  EXPECT_EQ(LoadStress("noise"), (sim::StressParams{"noise", 0.05, 0.0, 0}));
  EXPECT_EQ(LoadStress("dropout"), (sim::StressParams{"dropout", 0.0, 0.10, 0}));
  EXPECT_EQ(LoadStress("delay"), (sim::StressParams{"delay", 0.0, 0.0, 2}));
  EXPECT_EQ(LoadStress("combined"), (sim::StressParams{"combined", 0.02, 0.05, 1}));
}

TEST(ConfigTables, MethodsAreSpecSection5) {
  MethodParams dcada;
  dcada.kind = Method::kDcada;
  dcada.ablation = "none";
  dcada.update_interval = 3;
  dcada.candidates = 8;
  dcada.sigma = 0.05;
  dcada.alpha = 1.0;
  dcada.short_rollout_fraction = 0.25;
  dcada.accept_margin = 0.0;
  dcada.crn = true;
  dcada.eval_seeds = 1;
  EXPECT_EQ(LoadMethod("dcada"), dcada);

  MethodParams perturb;
  perturb.kind = Method::kRandomPerturb;
  perturb.ablation = "none";
  perturb.update_interval = 3;
  perturb.sigma = 0.05;
  EXPECT_EQ(LoadMethod("random_perturb"), perturb);

  MethodParams norm;
  norm.kind = Method::kObsNorm;
  norm.ablation = "none";
  norm.normalize_obs = true;
  EXPECT_EQ(LoadMethod("obs_norm"), norm);

  MethodParams ft;
  ft.kind = Method::kLocalFt;
  ft.ablation = "none";
  ft.update_interval = 1;
  ft.short_rollout_fraction = 0.25;
  ft.crn = true;
  ft.learning_rate = 3e-4;
  ft.grad_steps_per_episode = 1;
  ft.gamma = 0.99;
  ft.entropy_coef = 0.01;
  ft.grad_clip = 1.0;
  EXPECT_EQ(LoadMethod("local_ft"), ft);

  MethodParams shared;
  shared.kind = Method::kShared;
  shared.ablation = "none";
  EXPECT_EQ(LoadMethod("shared"), shared);
}

TEST(ConfigTables, AblationsOverrideDcada) {
  auto with = [](const std::string& ablation, auto change) {
    MethodParams p = LoadMethod("dcada");
    p.ablation = ablation;
    change(p);
    return p;
  };
  EXPECT_EQ(LoadMethod("dcada", "no_crn"), with("no_crn", [](MethodParams& p) { p.crn = false; }));
  EXPECT_EQ(LoadMethod("dcada", "m1"), with("m1", [](MethodParams& p) { p.candidates = 1; }));
  EXPECT_EQ(LoadMethod("dcada", "m4"), with("m4", [](MethodParams& p) { p.candidates = 4; }));
  EXPECT_EQ(LoadMethod("dcada", "always_best"),
            with("always_best", [](MethodParams& p) { p.always_accept = true; }));
  EXPECT_EQ(LoadMethod("dcada", "short_tc"),
            with("short_tc", [](MethodParams& p) { p.short_rollout_fraction = 0.1; }));
  EXPECT_EQ(LoadMethod("dcada", "long_tc"),
            with("long_tc", [](MethodParams& p) { p.short_rollout_fraction = 0.5; }));
  // "none" applies to every method and changes nothing
  EXPECT_EQ(LoadMethod("shared", "none").ablation, "none");
}

TEST(ConfigTables, UnknownNamesListTheAllowedOnes) {
  using test::ConfigErrorOf;
  EXPECT_EQ(ConfigErrorOf([] { LoadLevel("H9"); }), "unknown level 'H9'; allowed: H0, H1, H2, H3");
  EXPECT_EQ(ConfigErrorOf([] { LoadStress("loud"); }),
            "unknown stress condition 'loud'; allowed: clean, noise, dropout, delay, combined");
  EXPECT_EQ(ConfigErrorOf([] { LoadMethod("ppo"); }),
            "unknown method 'ppo'; allowed: dcada, random_perturb, obs_norm, local_ft, shared");
  EXPECT_EQ(ConfigErrorOf([] { LoadMethod("dcada", "m2"); }),
            "unknown ablation 'm2'; allowed: none, no_crn, m1, m4, always_best, short_tc, "
            "long_tc");
  EXPECT_EQ(ConfigErrorOf([] { LoadMethod("shared", "m4"); }),
            "ablation 'm4' applies to method 'dcada', not 'shared'");
}

TEST(ConfigTables, EnvFileFromDisk) {
  const test::TempDir dir;
  const auto file =
      dir.Write("mapping.pbtxt", std::string(*EmbeddedFile("configs/envs/mapping.pbtxt")));
  EXPECT_EQ(LoadEnvParamsFile(file, EnvKind::kMapping), LoadEnvParams(EnvKind::kMapping));
}

}  // namespace
}  // namespace dcada::config
