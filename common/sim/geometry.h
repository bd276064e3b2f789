#pragma once

#include <algorithm>
#include <cmath>

#include "common/sim/params.h"

namespace dcada::sim {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double Dot(Vec2 o) const { return x * o.x + y * o.y; }
  double Norm() const { return std::sqrt(x * x + y * y); }
  double SquaredNorm() const { return x * x + y * y; }
  bool operator==(const Vec2&) const = default;
};

inline double Distance(Vec2 a, Vec2 b) { return (a - b).Norm(); }

/// a * b + c as one fused multiply-add where the build has the instruction (__FMA__), else as a
/// product and a sum. The ray arithmetic spells its fusions out with this, so that the one-ray
/// and the many-ray code give the same bits whatever the compiler would contract; the spelled-out
/// forms are those GCC 12 chose for RayCircle before (the shipped results are unchanged).
inline double MulAdd(double a, double b, double c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  return a * b + c;
#endif
}

/// Wraps an angle to (-pi, pi].
double WrapAngle(double a);

/// Distance along the unit direction `dir` from `origin` to the first intersection with the
/// circle, 0 if the origin is inside it, or `max_dist` when the ray misses within max_dist.
double RayCircle(Vec2 origin, Vec2 dir, Vec2 center, double radius, double max_dist);

/// RayCircle in two parts, which the ray kernel (ray_kernel.h) runs for many rays of one origin:
/// |m|^2 - r^2 for m = origin - center (at most 0: the origin is inside the circle) ...
inline double RayCirclePower(Vec2 m, double radius) {
  return MulAdd(-radius, radius, MulAdd(m.x, m.x, m.y * m.y));
}
/// ... and, for a positive power, the nearer of the hit and max_dist (max_dist when the ray
/// points away or misses). Written without branches so that a loop over rays vectorises.
inline double RayCircleHit(Vec2 m, double power, Vec2 dir, double max_dist) {
  const double b = MulAdd(m.y, dir.y, m.x * dir.x);
  const double disc = MulAdd(b, b, -power);
  const double t = -b - std::sqrt(disc);  // NaN where disc < 0, and then not taken
  const double hit = std::min(t, max_dist);
  return (b > 0.0 || disc < 0.0) ? max_dist : hit;
}

/// Distance from `origin` (inside the square [0, size]^2) along `dir` to its boundary. Both
/// quotients of an axis are computed and the one the direction picks is kept (no branches).
inline double RayBounds(Vec2 origin, Vec2 dir, double size) {
  constexpr double kNever = 1e300;  // along an axis the ray does not move on
  const double up_x = (size - origin.x) / dir.x;
  const double down_x = -origin.x / dir.x;
  const double up_y = (size - origin.y) / dir.y;
  const double down_y = -origin.y / dir.y;
  const double tx = dir.x > 0.0 ? up_x : (dir.x < 0.0 ? down_x : kNever);
  const double ty = dir.y > 0.0 ? up_y : (dir.y < 0.0 ? down_y : kNever);
  return std::max(0.0, std::min(tx, ty));
}

/// True when the segment a-b passes closer than `radius` to `center`.
bool SegmentHitsCircle(Vec2 a, Vec2 b, Vec2 center, double radius);

}  // namespace dcada::sim
