#include "common/sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/sim/geometry.h"

namespace dcada::sim {
namespace {

constexpr double kPi = std::numbers::pi;

SensorSuite Lidar(int rays, double range) {
  SensorSuite s;
  s.has_lidar = true;
  s.lidar_rays = rays;
  s.lidar_range = range;
  s.has_rgb = true;
  s.has_depth = true;
  s.fov_deg = 60.0;
  return s;
}

// distance from the centre of a square of side `size` to its boundary along angle a
double SquareDistance(double size, double a) {
  return (size / 2.0) / std::max(std::abs(std::cos(a)), std::abs(std::sin(a)));
}

TEST(GeometryTest, RayCircleMatchesAnalyticIntersection) {
  // ray along +x from the origin towards a circle at (5, 1) of radius 2: x = 5 - sqrt(4 - 1)
  EXPECT_DOUBLE_EQ(RayCircle({0, 0}, {1, 0}, {5, 1}, 2.0, 100.0), 5.0 - std::sqrt(3.0));
  EXPECT_EQ(RayCircle({0, 0}, {-1, 0}, {5, 1}, 2.0, 100.0), 100.0);  // pointing away
  EXPECT_EQ(RayCircle({0, 0}, {1, 0}, {5, 3}, 2.0, 100.0), 100.0);   // passes by
  EXPECT_EQ(RayCircle({5, 1}, {1, 0}, {5, 1}, 2.0, 100.0), 0.0);     // inside
  EXPECT_EQ(RayCircle({0, 0}, {1, 0}, {5, 1}, 2.0, 2.0), 2.0);       // capped at max
}

TEST(GeometryTest, RayBoundsMatchesWalls) {
  EXPECT_DOUBLE_EQ(RayBounds({2, 3}, {1, 0}, 10.0), 8.0);
  EXPECT_DOUBLE_EQ(RayBounds({2, 3}, {0, -1}, 10.0), 3.0);
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(RayBounds({5, 5}, {s, s}, 10.0), 5.0 * std::sqrt(2.0), 1e-12);
}

TEST(GeometryTest, WrapAngleRange) {
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(0.25), 0.25, 1e-15);
}

TEST(LidarTest, DistancesAgainstCircleAndWallsAreAnalytic) {
  // robot at (5, 5) facing +x in a 10 x 10 world, obstacle at (7, 5) of radius 1, range 4
  std::vector<Circle> obstacles = {{7.0, 5.0, 1.0}};
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &obstacles;
  RobotState robot;
  robot.pos = {5.0, 5.0};
  robot.heading = 0.0;
  const SensorGeometry g = MakeSensorGeometry(Lidar(16, 4.0));
  core::Rng rng(1);
  std::vector<float> scratch;
  float out[kLidarOut];
  SenseLidar(g, scene, robot, /*noise_std=*/0.0, rng, &scratch, out);
  // ray 0 hits the circle at x = 6: distance 1 of range 4
  EXPECT_FLOAT_EQ(out[0], 0.25F);
  // ray 4 (90 degrees) and ray 12 (270) hit the walls at distance 5 > range: clipped to 1
  EXPECT_FLOAT_EQ(out[4], 1.0F);
  EXPECT_FLOAT_EQ(out[12], 1.0F);
  // ray 1 (22.5 degrees) grazes the circle: analytic chord intersection
  const double a = 2 * kPi / 16;
  const Vec2 dir{std::cos(a), std::sin(a)};
  const double b = (Vec2{5, 5} - Vec2{7, 5}).Dot(dir);
  const double c = 4.0 - 1.0;
  const double t = -b - std::sqrt(b * b - c);
  EXPECT_FLOAT_EQ(out[1], static_cast<float>(t / 4.0));
  // heading rotates the rays: facing +y, ray 0 is the wall at distance 5 (clipped) and ray 12
  // (pointing to -x in the robot frame turned to +x) sees the circle
  robot.heading = kPi / 2;
  SenseLidar(g, scene, robot, 0.0, rng, &scratch, out);
  EXPECT_FLOAT_EQ(out[0], 1.0F);
  EXPECT_FLOAT_EQ(out[12], 0.25F);
}

TEST(LidarTest, WallDistanceNormalisedByOwnRange) {
  std::vector<Circle> none;
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &none;
  RobotState robot;
  robot.pos = {2.0, 5.0};
  core::Rng rng(1);
  std::vector<float> scratch;
  float out[kLidarOut];
  SenseLidar(MakeSensorGeometry(Lidar(16, 8.0)), scene, robot, 0.0, rng, &scratch, out);
  EXPECT_FLOAT_EQ(out[8], 2.0F / 8.0F);  // -x wall at distance 2
  EXPECT_FLOAT_EQ(out[0], 1.0F);         // +x wall at 8 = range
  SenseLidar(MakeSensorGeometry(Lidar(16, 4.0)), scene, robot, 0.0, rng, &scratch, out);
  EXPECT_FLOAT_EQ(out[8], 0.5F);
}

TEST(LidarTest, ResamplingOf8_24_32RaysOnKnownGeometry) {
  // in an empty square seen from its centre, each native ray has an analytic distance; the
  // resampled ray k is the linear interpolation at fractional native index k n / 16
  std::vector<Circle> none;
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &none;
  RobotState robot;
  robot.pos = {5.0, 5.0};
  robot.heading = 0.1;
  core::Rng rng(1);
  std::vector<float> scratch;
  const double range = 10.0;
  for (int n : {8, 24, 32}) {
    float out[kLidarOut];
    SenseLidar(MakeSensorGeometry(Lidar(n, range)), scene, robot, 0.0, rng, &scratch, out);
    for (int k = 0; k < kLidarOut; ++k) {
      const double u = static_cast<double>(k) * n / kLidarOut;
      const int i0 = static_cast<int>(std::floor(u));
      const double f = u - i0;
      auto native = [&](int i) {
        return SquareDistance(10.0, robot.heading + 2 * kPi * (i % n) / n) / range;
      };
      const double expected = (1 - f) * native(i0) + f * native(i0 + 1);
      EXPECT_NEAR(out[k], expected, 2e-6) << "n=" << n << " k=" << k;
    }
  }
  // 32 rays pick every second native ray exactly: identical to a 16-ray scan
  float out16[kLidarOut];
  float out32[kLidarOut];
  SenseLidar(MakeSensorGeometry(Lidar(16, range)), scene, robot, 0.0, rng, &scratch, out16);
  SenseLidar(MakeSensorGeometry(Lidar(32, range)), scene, robot, 0.0, rng, &scratch, out32);
  for (int k = 0; k < kLidarOut; ++k) EXPECT_EQ(out16[k], out32[k]);
}

TEST(LidarTest, ResampleRaysInterpolatesCircularly) {
  std::vector<float> native = {0.0F, 0.8F, 0.4F, 0.2F, 1.0F, 0.6F, 0.3F, 0.9F};
  float out[kLidarOut];
  ResampleRays(native, out);
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(out[2 * k], native[static_cast<std::size_t>(k)]);
    const float next = native[static_cast<std::size_t>((k + 1) % 8)];
    EXPECT_FLOAT_EQ(out[2 * k + 1], 0.5F * (native[static_cast<std::size_t>(k)] + next));
  }
}

TEST(SensorFillTest, MissingModalitiesGetNeutralValues) {
  std::vector<Circle> obstacles = {{6.0, 5.0, 0.5}};
  Scene scene;
  scene.world_size = 10.0;
  scene.obstacles = &obstacles;
  RobotState robot;
  robot.pos = {5.0, 5.0};
  SensorSuite none;
  none.has_lidar = false;
  none.has_rgb = false;
  none.has_depth = false;
  const SensorGeometry g = MakeSensorGeometry(none);
  core::Rng rng(3);
  const core::Rng before = rng;
  std::vector<float> scratch;
  float lidar[kLidarOut], depth[kDepthOut], rgb[kRgbOut];
  SenseLidar(g, scene, robot, 0.1, rng, &scratch, lidar);
  SenseDepth(g, scene, robot, 8.0, 0.1, rng, depth);
  std::vector<VisualTarget> targets = {{{7.0, 5.0}, 0.2, 1.0F}};
  SenseRgb(g, obstacles, robot, targets, 8.0, 0.1, rng, rgb);
  for (float v : lidar) EXPECT_EQ(v, kLidarFill);
  for (float v : depth) EXPECT_EQ(v, kDepthFill);
  for (float v : rgb) EXPECT_EQ(v, kRgbFill);
  EXPECT_TRUE(rng == before) << "a missing sensor must not draw noise";
}

TEST(DepthTest, SweepCoversFovAndHitsObstacle) {
  std::vector<Circle> obstacles = {{8.0, 5.0, 1.0}};
  Scene scene;
  scene.world_size = 20.0;
  scene.obstacles = &obstacles;
  RobotState robot;
  robot.pos = {5.0, 5.0};
  SensorSuite s = Lidar(16, 5.0);
  s.fov_deg = 60.0;
  const SensorGeometry g = MakeSensorGeometry(s);
  core::Rng rng(1);
  float depth[kDepthOut];
  SenseDepth(g, scene, robot, 8.0, 0.0, rng, depth);
  // the two central rays (bearing +-1.875 degrees) hit the circle near x = 7
  const double a = (0.5 / 16.0) * (kPi / 3.0);
  const Vec2 dir{std::cos(a), std::sin(a)};
  EXPECT_FLOAT_EQ(depth[8], static_cast<float>(RayCircle({5, 5}, dir, {8, 5}, 1.0, 8.0) / 8.0));
  EXPECT_FLOAT_EQ(depth[7], depth[8]);  // symmetric
  // the outermost ray (bearing 28.1 degrees) misses the circle and reaches the far wall:
  // y = 20 is 15 away vertically -> capped by range 8
  EXPECT_FLOAT_EQ(depth[0], 1.0F);
}

TEST(RgbTest, EncodesNearestVisibleTargetsInFov) {
  std::vector<Circle> obstacles = {{5.0, 8.0, 0.5}};
  RobotState robot;
  robot.pos = {5.0, 5.0};
  robot.heading = kPi / 2;  // facing +y
  const SensorGeometry g = MakeSensorGeometry(Lidar(16, 5.0));
  core::Rng rng(1);
  std::vector<VisualTarget> targets = {
      {{5.0, 10.0}, 0.2, 1.0F},  // straight ahead but behind the obstacle: occluded
      {{6.0, 7.0}, 0.2, 0.5F},   // ahead-right, visible
      {{5.0, 3.0}, 0.2, 1.0F},   // behind: outside the FOV
      {{5.5, 6.0}, 0.2, 1.0F},   // nearest visible
      {{5.0, 14.0}, 0.2, 1.0F},  // beyond range
  };
  float rgb[kRgbOut];
  SenseRgb(g, obstacles, robot, targets, 8.0, 0.0, rng, rgb);
  const double d3 = std::sqrt(0.25 + 1.0);
  const double b3 = std::atan2(1.0, 0.5) - kPi / 2;
  EXPECT_FLOAT_EQ(rgb[0], static_cast<float>(1.0 - d3 / 8.0));
  EXPECT_FLOAT_EQ(rgb[1], static_cast<float>(std::sin(b3)));
  EXPECT_FLOAT_EQ(rgb[2], static_cast<float>(std::cos(b3)));
  EXPECT_EQ(rgb[3], 1.0F);
  const double d1 = std::sqrt(1.0 + 4.0);
  EXPECT_FLOAT_EQ(rgb[4], static_cast<float>(1.0 - d1 / 8.0));
  EXPECT_EQ(rgb[7], 0.5F);
  for (int k = 8; k < kRgbOut; ++k) EXPECT_EQ(rgb[k], 0.0F) << k;
}

}  // namespace
}  // namespace dcada::sim
