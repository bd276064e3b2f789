// The ray kernel against the one-ray reference: every lane has CastRay's bits, in random scenes
// that include origins inside circles, rays grazing circles and rays along the axes.
#include "common/sim/ray_kernel.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "common/core/rng.h"
#include "common/sim/geometry.h"

namespace dcada::sim {
namespace {

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

struct RandomScene {
  std::vector<Circle> obstacles;
  std::vector<Circle> targets;
  Scene scene;
};

RandomScene MakeScene(core::Rng& gen, double size) {
  const auto pos = [&](core::Rng& g) { return g.Uniform(0.0, size); };
  const auto radius = [](core::Rng& g) { return g.Uniform(0.05, 2.0); };
  const auto count = [](core::Rng& g) { return static_cast<int>(g.Below(21)); };
  RandomScene r;
  const int n = count(gen);
  for (int k = 0; k < n; ++k) r.obstacles.push_back({pos(gen), pos(gen), radius(gen)});
  if (count(gen) % 2 == 0) {
    const int m = count(gen) / 4;
    for (int k = 0; k < m; ++k) r.targets.push_back({pos(gen), pos(gen), radius(gen)});
  }
  r.scene.world_size = size;
  r.scene.num_robots = count(gen) % 4;
  for (int k = 0; k < r.scene.num_robots; ++k) {
    r.scene.robots[static_cast<std::size_t>(k)] = {pos(gen), pos(gen), 0.25};
  }
  return r;
}

void ExpectSameAsCastRay(const Scene& scene, Vec2 origin, const std::vector<double>& dx,
                         const std::vector<double>& dy, double max_dist, int* checked) {
  const int n = static_cast<int>(dx.size());
  std::vector<double> out(dx.size(), -1.0);
  CastRays(scene, origin, dx.data(), dy.data(), n, max_dist, out.data());
  for (int j = 0; j < n; ++j) {
    const auto u = static_cast<std::size_t>(j);
    const double ref = CastRay(scene, origin, {dx[u], dy[u]}, max_dist);
    ASSERT_EQ(Bits(out[u]), Bits(ref))
        << "ray " << j << " of " << n << ": " << out[u] << " vs " << ref << " from (" << origin.x
        << ", " << origin.y << ") along (" << dx[u] << ", " << dy[u] << ")";
    ++*checked;
  }
}

TEST(RayKernelTest, EveryLaneHasTheBitsOfCastRay) {
  core::Rng gen(12345);
  const auto angle = [](core::Rng& g) { return g.Uniform(-std::numbers::pi, std::numbers::pi); };
  const auto unit = [](core::Rng& g) { return g.Uniform(); };
  const auto rays = [](core::Rng& g) { return 1 + static_cast<int>(g.Below(kRayChunk)); };
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double size = trial % 3 == 0 ? 20.0 : 30.0;
    const RandomScene r = MakeScene(gen, size);
    Scene scene = r.scene;
    scene.obstacles = &r.obstacles;
    scene.targets = r.targets.empty() ? nullptr : &r.targets;
    // an origin anywhere, sometimes on a circle's centre or just outside its rim
    Vec2 origin{unit(gen) * size, unit(gen) * size};
    if (!r.obstacles.empty() && trial % 5 == 0) {
      const Circle& c = r.obstacles.front();
      const double a = angle(gen);
      const double rim = trial % 10 == 0 ? 0.0 : c.r * (1.0 + 1e-12);
      origin = {c.x + rim * std::cos(a), c.y + rim * std::sin(a)};
    }
    const int n = rays(gen);
    std::vector<double> dx;
    std::vector<double> dy;
    const double heading = angle(gen);
    for (int j = 0; j < n; ++j) {
      // sensor-like sweeps, axis-aligned rays and rays aimed at a circle's rim (tangents)
      double a = heading + 2.0 * std::numbers::pi * j / n;
      if (trial % 7 == 0) a = std::numbers::pi / 2.0 * j;
      if (trial % 11 == 0 && !r.obstacles.empty()) {
        const Circle& c = r.obstacles[static_cast<std::size_t>(j) % r.obstacles.size()];
        const double dist = std::hypot(c.x - origin.x, c.y - origin.y);
        if (dist > c.r) a = std::atan2(c.y - origin.y, c.x - origin.x) + std::asin(c.r / dist);
      }
      dx.push_back(std::cos(a));
      dy.push_back(std::sin(a));
    }
    const double max_dist = trial % 4 == 0 ? 1e9 : 0.5 + 8.0 * unit(gen);
    ExpectSameAsCastRay(scene, origin, dx, dy, max_dist, &checked);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(checked, 100000);
}

TEST(RayKernelTest, InsideACircleEveryRayIsZero) {
  const std::vector<Circle> obstacles{{5.0, 5.0, 1.0}, {5.5, 5.0, 2.0}};
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &obstacles;
  const std::vector<double> dx{1.0, 0.0, -1.0, 0.0};
  const std::vector<double> dy{0.0, 1.0, 0.0, -1.0};
  std::vector<double> out(4, -1.0);
  CastRays(scene, {5.0, 5.0}, dx.data(), dy.data(), 4, 8.0, out.data());
  for (const double d : out) EXPECT_EQ(Bits(d), Bits(0.0));
}

TEST(RayKernelTest, RejectsMoreRaysThanAChunk) {
  const std::vector<Circle> none;
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &none;
  std::vector<double> d(kRayChunk + 1, 1.0);
  EXPECT_THROW(CastRays(scene, {1.0, 1.0}, d.data(), d.data(), kRayChunk + 1, 5.0, d.data()),
               std::invalid_argument);
}

// the sensors through the kernel against the sensors written with CastRay ray by ray (the
// code before the kernel): the same readings, noise included, for 16 to 40 native rays
TEST(RayKernelTest, LidarAndDepthReadTheSameAsRayByRay) {
  core::Rng gen(99);
  const auto unit = [](core::Rng& g) { return g.Uniform(); };
  for (int trial = 0; trial < 2000; ++trial) {
    const RandomScene r = MakeScene(gen, 20.0);
    Scene scene = r.scene;
    scene.obstacles = &r.obstacles;
    SensorSuite suite;
    suite.has_lidar = true;
    suite.lidar_rays = 16 + trial % 25;
    suite.lidar_range = 3.0 + 4.0 * unit(gen);
    suite.has_depth = true;
    suite.fov_deg = 40.0 + 60.0 * unit(gen);
    const SensorGeometry g = MakeSensorGeometry(suite);
    RobotState robot;
    robot.pos = {1.0 + 18.0 * unit(gen), 1.0 + 18.0 * unit(gen)};
    robot.heading = std::numbers::pi * (2.0 * unit(gen) - 1.0);
    const double noise = trial % 2 == 0 ? 0.0 : 0.01;
    core::Rng rng(static_cast<std::uint64_t>(trial), core::Stream::kSensorNoise, 0);
    core::Rng ref_rng = rng;
    std::vector<float> scratch;
    std::array<float, kLidarOut> lidar{};
    std::array<float, kDepthOut> depth{};
    SenseLidar(g, scene, robot, noise, rng, &scratch, lidar.data());
    SenseDepth(g, scene, robot, 8.0, noise, rng, depth.data());
    // the reference: ray by ray
    const double c = std::cos(robot.heading);
    const double s = std::sin(robot.heading);
    const auto rotate = [&](Vec2 v) { return Vec2{c * v.x - s * v.y, s * v.x + c * v.y}; };
    std::vector<float> native;
    for (const Vec2& dir : g.lidar_dirs) {
      const double d = CastRay(scene, robot.pos, rotate(dir), suite.lidar_range);
      native.push_back(static_cast<float>(
          std::clamp(d / suite.lidar_range + noise * ref_rng.Normal(), 0.0, 1.0)));
    }
    std::array<float, kLidarOut> ref_lidar{};
    ResampleRays(native, ref_lidar.data());
    std::array<float, kDepthOut> ref_depth{};
    for (int k = 0; k < kDepthOut; ++k) {
      const double d =
          CastRay(scene, robot.pos, rotate(g.depth_dirs[static_cast<std::size_t>(k)]), 8.0);
      ref_depth[static_cast<std::size_t>(k)] =
          static_cast<float>(std::clamp(d / 8.0 + noise * ref_rng.Normal(), 0.0, 1.0));
    }
    ASSERT_EQ(lidar, ref_lidar) << "trial " << trial;
    ASSERT_EQ(depth, ref_depth) << "trial " << trial;
  }
}

}  // namespace
}  // namespace dcada::sim
