// the paper world preset (configs/envs/paper/): the published rules that differ from the default
// world, checked on worlds built from the shipped configs
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/config/tables.h"
#include "common/sim/world.h"

namespace dcada::sim {
namespace {

constexpr EnvKind kEnvs[] = {EnvKind::kWarehouse, EnvKind::kSearchRescue, EnvKind::kMapping};

World PaperWorld(EnvKind env, const char* level = "H0") {
  return World(config::LoadEnvParams(env, "paper"), config::LoadLevel(level),
               config::LoadStress("clean"));
}

JointAction Constant(float x, float y) {
  JointAction a{};
  for (auto& act : a) act = {x, y};
  return a;
}

TEST(PaperWorld, ZeroActionCoversAboutHalfTheMapAtTheStart) {
  // quadrant spawn and 7 x 7 blocks of the 20 x 20 grid: four blocks of 49 cells, at most 196
  // of 400 (0.49), a little less where two blocks touch the same column or row
  const World w = PaperWorld(EnvKind::kMapping);
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    WorldState s;
    w.Reset(seed, &s);
    const StepResult r = w.Step(Constant(0, 0), &s);
    EXPECT_FALSE(r.done);
    EXPECT_LE(s.counters.coverage, 196.0 / 400.0) << seed;
    EXPECT_GE(s.counters.coverage, 150.0 / 400.0) << seed;
    EXPECT_EQ(s.grid_explorable, 400);
    EXPECT_EQ(s.obstacles.size(), 10U);
    EXPECT_EQ(s.targets.size(), 8U);
  }
}

TEST(PaperWorld, ActionsAreWorldFrameVelocities) {
  // whatever the heading, action (1, 0) moves +x by dt * max_speed, unless blocked or clipped
  for (EnvKind env : kEnvs) {
    const World w = PaperWorld(env);
    WorldState s;
    w.Reset(3, &s);
    const auto before = s.robots;
    w.Step(Constant(1, 0), &s);
    for (std::size_t i = 0; i < kNumRobots; ++i) {
      // the observed velocity is the command, also after a rejected move
      EXPECT_EQ(s.robots[i].vel.x, 1.0);
      EXPECT_EQ(s.robots[i].vel.y, 0.0);
      EXPECT_EQ(s.robots[i].heading, 0.0);
      if (s.counters.rejected_moves == 0) {
        EXPECT_NEAR(s.robots[i].pos.x - before[i].pos.x, 0.1, 1e-12);
        EXPECT_EQ(s.robots[i].pos.y, before[i].pos.y);
      }
    }
  }
}

TEST(PaperWorld, SlowCommandsKeepTheHeading) {
  const World w = PaperWorld(EnvKind::kMapping);
  WorldState s;
  w.Reset(5, &s);
  w.Step(Constant(0, 1), &s);
  for (const auto& r : s.robots) EXPECT_NEAR(r.heading, std::acos(0.0), 1e-12);
  w.Step(Constant(0.005F, 0), &s);  // norm 0.005 < 0.01: the heading stays
  for (const auto& r : s.robots) EXPECT_NEAR(r.heading, std::acos(0.0), 1e-12);
}

TEST(PaperWorld, LidarSeesTheTargetsAndDepthDoesNot) {
  // the same episodes with targets invisible to LiDAR: LiDAR rays can only get shorter when
  // targets are seen; depth is unchanged
  for (EnvKind env : kEnvs) {
    EnvParams seen = config::LoadEnvParams(env, "paper");
    EnvParams unseen = seen;
    unseen.common.lidar_target_radius = 0.0;
    const World a(seen, config::LoadLevel("H0"), config::LoadStress("clean"));
    const World b(unseen, config::LoadLevel("H0"), config::LoadStress("clean"));
    const ObsLayout& l = a.layout();
    int shorter = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      WorldState sa;
      WorldState sb;
      a.Reset(seed, &sa);
      b.Reset(seed, &sb);
      for (int i = 0; i < kNumRobots; ++i) {
        const float* oa = a.Observation(sa, i);
        const float* ob = b.Observation(sb, i);
        for (int k = 0; k < kLidarOut; ++k) {
          // (the rays carry the same noise draws; a hit changes the clean distance only)
          EXPECT_LE(oa[l.lidar_offset() + k], ob[l.lidar_offset() + k] + 1e-6F);
          shorter += oa[l.lidar_offset() + k] < ob[l.lidar_offset() + k] ? 1 : 0;
        }
        for (int k = 0; k < kDepthOut; ++k) {
          EXPECT_EQ(oa[l.depth_offset() + k], ob[l.depth_offset() + k]);
        }
      }
    }
    EXPECT_GT(shorter, 0) << EnvName(env);
  }
}

TEST(PaperWorld, VictimHealthIsOnTheHundredScale) {
  const World w = PaperWorld(EnvKind::kSearchRescue);
  WorldState s;
  w.Reset(2, &s);
  for (const Target& t : s.targets) EXPECT_EQ(t.health, 100.0);
  for (int k = 0; k < 10; ++k) w.Step(Constant(0, 0), &s);
  for (const Target& t : s.targets) {
    if (t.active) {
      EXPECT_NEAR(t.health, 99.0, 1e-9);
    }
  }
  // the RGB class of a victim is its health over the initial health, in [0, 1]
  const ObsLayout& l = w.layout();
  for (int i = 0; i < kNumRobots; ++i) {
    const float* o = w.Observation(s, i);
    for (int m = 0; m < kRgbTargets; ++m) {
      const float cls = o[l.rgb_offset() + m * kRgbFeatures + 3];
      EXPECT_GE(cls, 0.0F);
      EXPECT_LE(cls, 1.0F);
    }
  }
}

TEST(PaperWorld, WarehouseExtraIsTheVectorToEachZone) {
  const World w = PaperWorld(EnvKind::kWarehouse);
  WorldState s;
  w.Reset(4, &s);
  EXPECT_EQ(std::count_if(s.targets.begin(), s.targets.end(),
                          [](const Target& t) { return t.kind == TargetKind::kPackage; }),
            8);
  for (const Target& t : s.targets) {
    if (t.kind != TargetKind::kPackage) continue;
    EXPECT_GE(t.pos.x, 2.0);
    EXPECT_LE(t.pos.x, 18.0);
    for (const Circle& shelf : s.obstacles) {
      EXPECT_GE(std::hypot(t.pos.x - shelf.x, t.pos.y - shelf.y), 2.0);
    }
  }
  const ObsLayout& l = w.layout();
  for (int i = 0; i < kNumRobots; ++i) {
    const float* o = w.Observation(s, i) + l.extra_offset();
    const Vec2 p = s.robots[static_cast<std::size_t>(i)].pos;
    EXPECT_EQ(o[0], 0.0F);
    EXPECT_EQ(o[1], static_cast<float>((2.0 - p.x) / 20.0));
    EXPECT_EQ(o[2], static_cast<float>((10.0 - p.y) / 20.0));
    EXPECT_EQ(o[3], static_cast<float>((18.0 - p.x) / 20.0));
    EXPECT_EQ(o[4], static_cast<float>((10.0 - p.y) / 20.0));
  }
}

TEST(PaperWorld, RobotsStartInTheirQuadrantsAndTheSameSeedIsTheSameEpisode) {
  for (EnvKind env : kEnvs) {
    const World w = PaperWorld(env, "H3");
    const double size = env == EnvKind::kSearchRescue ? 30.0 : 20.0;
    WorldState a;
    WorldState b;
    w.Reset(11, &a);
    w.Reset(11, &b);
    for (std::size_t i = 0; i < kNumRobots; ++i) {
      const double cx = (i % 2 == 0 ? 0.25 : 0.75) * size;
      const double cy = (i < 2 ? 0.25 : 0.75) * size;
      EXPECT_LE(std::abs(a.robots[i].pos.x - cx), 2.0);
      EXPECT_LE(std::abs(a.robots[i].pos.y - cy), 2.0);
    }
    for (int t = 0; t < 50 && !a.done; ++t) {
      w.Step(Constant(0.3F, -0.7F), &a);
      w.Step(Constant(0.3F, -0.7F), &b);
    }
    EXPECT_EQ(a.obs, b.obs);
    EXPECT_EQ(a.episode_return, b.episode_return);
  }
}

}  // namespace
}  // namespace dcada::sim
