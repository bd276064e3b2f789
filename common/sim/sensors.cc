#include "common/sim/sensors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "common/sim/ray_kernel.h"

namespace dcada::sim {
namespace {

Vec2 Rotate(Vec2 v, double c, double s) { return {c * v.x - s * v.y, s * v.x + c * v.y}; }

float Clip01(double v) { return static_cast<float>(std::clamp(v, 0.0, 1.0)); }

// up to kRayChunk rays of one sensor, rotated by the robot's heading, and their distances
struct Chunk {
  std::array<double, kRayChunk> dx{};
  std::array<double, kRayChunk> dy{};
  std::array<double, kRayChunk> d{};
  void Aim(const Vec2* dirs, int count, double c, double s) {
    for (int j = 0; j < count; ++j) {
      const Vec2 v = Rotate(dirs[j], c, s);
      dx[static_cast<std::size_t>(j)] = v.x;
      dy[static_cast<std::size_t>(j)] = v.y;
    }
  }
};

}  // namespace

SensorGeometry MakeSensorGeometry(const SensorSuite& suite) {
  SensorGeometry g;
  g.suite = suite;
  if (suite.has_lidar) {
    for (int j = 0; j < suite.lidar_rays; ++j) {
      const double a = 2.0 * std::numbers::pi * j / suite.lidar_rays;
      g.lidar_dirs.push_back({std::cos(a), std::sin(a)});
    }
  }
  const double fov = suite.fov_deg * std::numbers::pi / 180.0;
  g.half_fov = fov / 2.0;
  for (int k = 0; k < kDepthOut; ++k) {
    const double a = -g.half_fov + fov * (k + 0.5) / kDepthOut;
    g.depth_dirs.push_back({std::cos(a), std::sin(a)});
  }
  return g;
}

double CastRay(const Scene& scene, Vec2 origin, Vec2 dir, double max_dist) {
  double d = std::min(max_dist, RayBounds(origin, dir, scene.world_size));
  for (const Circle& c : *scene.obstacles) d = RayCircle(origin, dir, {c.x, c.y}, c.r, d);
  for (int k = 0; k < scene.num_robots; ++k) {
    const Circle& c = scene.robots[static_cast<std::size_t>(k)];
    d = RayCircle(origin, dir, {c.x, c.y}, c.r, d);
  }
  if (scene.targets != nullptr) {
    for (const Circle& c : *scene.targets) d = RayCircle(origin, dir, {c.x, c.y}, c.r, d);
  }
  return d;
}

void ResampleRays(const std::vector<float>& native, float* out) {
  // output ray k sits at angle 2 pi k / 16, i.e. at fractional native index k n / 16
  const int n = static_cast<int>(native.size());
  for (int k = 0; k < kLidarOut; ++k) {
    const int num = k * n;
    const int i0 = num / kLidarOut;
    const int rem = num % kLidarOut;
    const float f = static_cast<float>(rem) / static_cast<float>(kLidarOut);
    const float a = native[static_cast<std::size_t>(i0 % n)];
    const float b = native[static_cast<std::size_t>((i0 + 1) % n)];
    out[k] = rem == 0 ? a : a + f * (b - a);
  }
}

void SenseLidar(const SensorGeometry& g, const Scene& scene, const RobotState& robot,
                double noise_std, core::Rng& rng, std::vector<float>* scratch, float* out) {
  if (!g.suite.has_lidar) {
    std::fill(out, out + kLidarOut, kLidarFill);
    return;
  }
  // native rays, normalised by this robot's own range, with seeded noise
  const double c = std::cos(robot.heading);
  const double s = std::sin(robot.heading);
  const double range = g.suite.lidar_range;
  const int n = static_cast<int>(g.lidar_dirs.size());
  scratch->resize(g.lidar_dirs.size());
  // the rays in chunks, side by side (CastRays); then the noise, ray by ray in order
  for (int start = 0; start < n; start += kRayChunk) {
    const int count = std::min(kRayChunk, n - start);
    Chunk ch;
    ch.Aim(g.lidar_dirs.data() + start, count, c, s);
    CastRays(scene, robot.pos, ch.dx.data(), ch.dy.data(), count, range, ch.d.data());
    for (int j = 0; j < count; ++j) {
      (*scratch)[static_cast<std::size_t>(start + j)] =
          Clip01(ch.d[static_cast<std::size_t>(j)] / range + noise_std * rng.Normal());
    }
  }
  ResampleRays(*scratch, out);
}

void SenseDepth(const SensorGeometry& g, const Scene& scene, const RobotState& robot,
                double depth_range, double noise_std, core::Rng& rng, float* out) {
  if (!g.suite.has_depth) {
    std::fill(out, out + kDepthOut, kDepthFill);
    return;
  }
  const double c = std::cos(robot.heading);
  const double s = std::sin(robot.heading);
  static_assert(kDepthOut <= kRayChunk);
  Chunk ch;
  ch.Aim(g.depth_dirs.data(), kDepthOut, c, s);
  CastRays(scene, robot.pos, ch.dx.data(), ch.dy.data(), kDepthOut, depth_range, ch.d.data());
  for (int k = 0; k < kDepthOut; ++k) {
    out[k] = Clip01(ch.d[static_cast<std::size_t>(k)] / depth_range + noise_std * rng.Normal());
  }
}

void SenseRgb(const SensorGeometry& g, const std::vector<Circle>& obstacles,
              const RobotState& robot, const std::vector<VisualTarget>& targets, double depth_range,
              double noise_std, core::Rng& rng, float* out) {
  std::fill(out, out + kRgbOut, kRgbFill);
  if (!g.suite.has_rgb) return;
  // visible targets: inside range and FOV, line of sight not blocked by an obstacle
  struct Seen {
    double dist;
    double bearing;
    std::size_t index;
  };
  std::array<Seen, 64> seen{};
  std::size_t count = 0;
  for (std::size_t k = 0; k < targets.size() && count < seen.size(); ++k) {
    const Vec2 rel = targets[k].pos - robot.pos;
    const double d = rel.Norm();
    if (d > depth_range) continue;
    const double bearing = WrapAngle(std::atan2(rel.y, rel.x) - robot.heading);
    if (std::abs(bearing) > g.half_fov) continue;
    const bool blocked = std::any_of(obstacles.begin(), obstacles.end(), [&](const Circle& c) {
      return SegmentHitsCircle(robot.pos, targets[k].pos, {c.x, c.y}, c.r) &&
             Distance(robot.pos, {c.x, c.y}) - c.r < d - targets[k].radius;
    });
    if (!blocked) seen[count++] = {d, bearing, k};
  }
  std::sort(seen.begin(), seen.begin() + static_cast<std::ptrdiff_t>(count),
            [](const Seen& a, const Seen& b) {
              return a.dist < b.dist || (a.dist == b.dist && a.index < b.index);
            });
  const std::size_t shown = std::min<std::size_t>(count, kRgbTargets);
  for (std::size_t m = 0; m < shown; ++m) {
    float* f = out + m * kRgbFeatures;
    f[0] = Clip01(1.0 - seen[m].dist / depth_range + noise_std * rng.Normal());
    f[1] = static_cast<float>(std::sin(seen[m].bearing));
    f[2] = static_cast<float>(std::cos(seen[m].bearing));
    f[3] = targets[seen[m].index].cls;
  }
}

}  // namespace dcada::sim
