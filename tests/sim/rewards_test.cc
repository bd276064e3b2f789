// each reward term of docs/SIMULATOR.md §Rewards on hand-built states
#include <gtest/gtest.h>

#include <cmath>

#include "common/sim/task.h"

namespace dcada::sim {
namespace {

CommonParams Common() {
  CommonParams c;
  c.horizon = 500;
  c.dt = 0.1;
  c.max_speed = 1.0;
  c.robot_radius = 0.25;
  c.collision_radius = 0.5;
  c.depth_range = 8.0;
  return c;
}

WarehouseParams Warehouse() {
  WarehouseParams p;
  p.world_size = 20.0;
  p.dropoff_zones = {{1.5, 10.0, 1.5}, {18.5, 10.0, 1.5}};
  p.num_packages = 2;
  p.pickup_radius = 0.6;
  p.package_radius = 0.15;
  p.spawn_jitter = 1.0;
  p.success_delivered = 2;
  p.goal_summary_radius = 40.0;
  return p;
}

Target Package(double x, double y) {
  Target t;
  t.kind = TargetKind::kPackage;
  t.pos = {x, y};
  t.radius = 0.15;
  return t;
}

// robots far apart at fixed spots; robot 0 is the one the tests move
WorldState Base() {
  WorldState s;
  s.robots[0].pos = {10.0, 10.0};
  s.robots[1].pos = {4.0, 4.0};
  s.robots[2].pos = {16.0, 4.0};
  s.robots[3].pos = {4.0, 16.0};
  return s;
}

TEST(WarehouseRewardTest, StepCostAndDistanceShaping) {
  auto task = MakeWarehouseTask(Common(), Warehouse());
  WorldState s = Base();
  s.targets = {Package(12.0, 10.0), Package(4.0, 7.0)};
  const EpisodeCounters before = s.counters;
  const double r = task->Update(before, &s);
  // nearest pending package per robot: 2, 3, dist((16,4),(12,10)), 3
  const double d2 = std::sqrt(16.0 + 36.0);
  const double shaping = (20 - 2.0) + (20 - 3.0) + (20 - d2) + (20 - 9.0);
  EXPECT_NEAR(r, -0.1 + 0.01 * shaping, 1e-12);
  EXPECT_EQ(s.counters.picked_up, 0);
}

TEST(WarehouseRewardTest, PickupDeliveryAndCollisionTerms) {
  auto task = MakeWarehouseTask(Common(), Warehouse());
  WorldState s = Base();
  s.targets = {Package(10.3, 10.0), Package(4.0, 7.0)};
  // robot 0 stands within the pickup radius of package 0
  EpisodeCounters before = s.counters;
  double r = task->Update(before, &s);
  EXPECT_EQ(s.counters.picked_up, 1);
  EXPECT_EQ(s.robots[0].carrying, 0);
  EXPECT_FALSE(s.targets[0].active);
  // carrying: robot 0's distance is to the nearest zone centre (1.5, 10) = 8.5
  const double others = (20 - 3.0) + (20 - std::sqrt(144.0 + 9.0)) + (20 - 9.0);
  EXPECT_NEAR(r, -0.1 + 1.0 + 0.01 * ((20 - 8.5) + others), 1e-12);
  // delivery: robot 0 enters a zone; a collision event counted this step costs 10
  before = s.counters;
  s.robots[0].pos = {2.0, 10.0};
  s.counters.collisions += 1;
  r = task->Update(before, &s);
  EXPECT_EQ(s.counters.delivered, 1);
  EXPECT_EQ(s.robots[0].carrying, -1);
  const double d0 = std::sqrt(4.0 + 9.0);  // to the remaining package at (4, 7)
  const double shaping = (20 - d0) + others;
  EXPECT_NEAR(r, -0.1 + 100.0 - 10.0 + 0.01 * shaping, 1e-12);
  EXPECT_FALSE(s.success);
  EXPECT_DOUBLE_EQ(task->Progress(s), 0.5);
}

TEST(WarehouseRewardTest, NoPendingPackageContributesNoShaping) {
  auto task = MakeWarehouseTask(Common(), Warehouse());
  WorldState s = Base();
  Target gone = Package(12.0, 12.0);
  gone.active = false;
  s.targets = {gone};
  EXPECT_NEAR(task->Update(s.counters, &s), -0.1, 1e-12);
}

TEST(WarehouseRewardTest, GoalSummaryIsTheCurrentTargetInTheRobotFrame) {
  auto task = MakeWarehouseTask(Common(), Warehouse());
  WorldState s = Base();
  s.t = 100;
  s.targets = {Package(12.0, 10.0), Package(4.0, 7.0)};
  s.robots[0].heading = 1.5707963267948966;  // facing +y: a target at +x is to the right
  float extra[5];
  task->Extra(s, 0, extra);
  EXPECT_EQ(extra[0], 0.0F);  // not carrying
  EXPECT_NEAR(extra[1], 0.0F, 1e-7);
  EXPECT_NEAR(extra[2], -2.0F / 20.0F, 1e-7);  // 2 units to the right = -y in the robot frame
  EXPECT_EQ(extra[3], 0.0F);
  EXPECT_FLOAT_EQ(extra[4], 0.8F);
  // carrying: the nearest zone (1.5, 10), 8.5 behind a robot facing +x
  s.robots[0].heading = 0.0;
  s.robots[0].carrying = 0;
  s.targets[0].active = false;
  task->Extra(s, 0, extra);
  EXPECT_EQ(extra[0], 1.0F);
  EXPECT_NEAR(extra[1], -8.5F / 20.0F, 1e-7);
  EXPECT_NEAR(extra[2], 0.0F, 1e-7);
  // no pending package and not carrying: no goal
  s.robots[0].carrying = -1;
  s.targets[1].active = false;
  task->Extra(s, 0, extra);
  EXPECT_EQ(extra[1], 0.0F);
  EXPECT_EQ(extra[2], 0.0F);
}

TEST(WarehouseRewardTest, GoalSummaryOmitsPackagesBeyondItsRadius) {
  WarehouseParams params = Warehouse();
  params.goal_summary_radius = 5.0;
  auto task = MakeWarehouseTask(Common(), params);
  WorldState s = Base();
  s.targets = {Package(16.0, 10.0)};  // 6 units from the robot at (10, 10)
  float extra[5];
  task->Extra(s, 0, extra);
  EXPECT_EQ(extra[1], 0.0F);
  EXPECT_EQ(extra[2], 0.0F);
  s.targets[0].pos = {14.5, 10.0};  // 4.5 units: inside the radius
  task->Extra(s, 0, extra);
  EXPECT_NEAR(extra[1], 4.5F / 20.0F, 1e-7);
  EXPECT_NEAR(extra[2], 0.0F, 1e-7);
  // the drop-off zone is given while carrying, however far (8.5 units here)
  s.robots[0].carrying = 0;
  s.targets[0].active = false;
  task->Extra(s, 0, extra);
  EXPECT_NEAR(extra[1], -8.5F / 20.0F, 1e-7);
}

SearchRescueParams Rescue() {
  SearchRescueParams p;
  p.world_size = 30.0;
  p.num_victims = 2;
  p.detection_radius = 3.0;
  p.rescue_radius = 1.0;
  p.health_decay = 0.01;
  p.coverage_cell = 3.0;
  p.success_rescued = 2;
  return p;
}

Target Victim(double x, double y, double health) {
  Target t;
  t.kind = TargetKind::kVictim;
  t.pos = {x, y};
  t.health = health;
  return t;
}

TEST(SearchRescueRewardTest, FoundRescuedHealthAndCoverageTerms) {
  auto task = MakeSearchRescueTask(Common(), Rescue());
  WorldState s;
  // all robots in one coarse cell (cell (3, 3) of 10 x 10): coverage 1/100
  for (auto& r : s.robots) r.pos = {10.5, 10.5};
  s.grid.assign(100, 0);
  s.grid_explorable = 100;
  s.targets = {Victim(12.5, 10.5, 0.8), Victim(11.0, 10.5, 0.5), Victim(25, 25, 1.0)};
  const double r = task->Update(s.counters, &s);
  // victim 0 found (distance 2 <= 3), victim 1 found and rescued (0.5 <= 1) with health
  // 0.5 - 0.01 at rescue time
  EXPECT_EQ(s.counters.found, 2);
  EXPECT_EQ(s.counters.rescued, 1);
  EXPECT_NEAR(s.counters.coverage, 0.01, 1e-15);
  EXPECT_NEAR(r, -0.1 + 5.0 * 2 + 20.0 * 1 + 0.1 * 0.49 + 0.5 * 0.01, 1e-12);
  EXPECT_NEAR(s.targets[0].health, 0.79, 1e-12);
  EXPECT_NEAR(s.targets[2].health, 0.99, 1e-12);
  EXPECT_FALSE(s.targets[1].active);
  EXPECT_FALSE(s.success);
  // a second step: nothing new is found, the coverage term stays
  const double r2 = task->Update(s.counters, &s);
  EXPECT_NEAR(r2, -0.1 + 0.5 * 0.01, 1e-12);
}

TEST(SearchRescueRewardTest, SecondRescueIsSuccess) {
  auto task = MakeSearchRescueTask(Common(), Rescue());
  WorldState s;
  for (auto& r : s.robots) r.pos = {10.5, 10.5};
  s.grid.assign(100, 0);
  s.grid_explorable = 100;
  s.targets = {Victim(10.6, 10.5, 0.3), Victim(11.0, 10.5, 0.2)};
  task->Update(s.counters, &s);
  EXPECT_EQ(s.counters.rescued, 2);
  EXPECT_TRUE(s.success);
  EXPECT_DOUBLE_EQ(task->Progress(s), 1.0);
  EXPECT_NEAR(s.counters.health_rescued, 0.29 + 0.19, 1e-12);
}

MappingParams Mapping() {
  MappingParams p;
  p.world_size = 20.0;
  p.cell_size = 0.5;
  p.sensing_radius = 2.0;
  p.spawn_spacing = 1.5;
  p.success_coverage = 0.75;
  return p;
}

TEST(MappingRewardTest, CoverageDeltaAndSpreadTerms) {
  auto task = MakeMappingTask(Common(), Mapping());
  WorldState s;
  core::Rng layout(1);
  task->Reset(layout, &s);
  const double c0 = s.counters.coverage;
  ASSERT_GT(c0, 0.0);
  const auto start = s.robots;
  // move the robots to the four corners of a square of side 8 around (10, 10)
  s.robots[0].pos = {6.0, 6.0};
  s.robots[1].pos = {14.0, 6.0};
  s.robots[2].pos = {6.0, 14.0};
  s.robots[3].pos = {14.0, 14.0};
  const EpisodeCounters before = s.counters;
  const double r = task->Update(before, &s);
  const double c1 = s.counters.coverage;
  EXPECT_GT(c1, c0);
  const double spread = std::sqrt(32.0);  // every robot is 4 sqrt(2) from the centroid
  EXPECT_NEAR(r, -0.1 + 10.0 * c1 + 50.0 * (c1 - c0) + 0.5 * spread, 1e-12);
  // cells within 2.0 of a robot, counted directly on the 40 x 40 grid
  int expected = 0;
  for (int cy = 0; cy < 40; ++cy) {
    for (int cx = 0; cx < 40; ++cx) {
      const Vec2 c{(cx + 0.5) * 0.5, (cy + 0.5) * 0.5};
      bool seen = false;
      for (const auto& rb : s.robots) seen = seen || (c - rb.pos).SquaredNorm() <= 4.0;
      for (const auto& rb : start) seen = seen || (c - rb.pos).SquaredNorm() <= 4.0;
      expected += seen ? 1 : 0;
    }
  }
  // explored = the union of the disks at the start and after the move
  EXPECT_EQ(s.grid_explored, expected);
  EXPECT_DOUBLE_EQ(c1, expected / 1600.0);
  EXPECT_EQ(s.grid_explorable, 1600);
}

}  // namespace
}  // namespace dcada::sim
