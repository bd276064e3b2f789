#pragma once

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

/// Distance from `origin` (inside the square [0, size]^2) along `dir` to its boundary.
double RayBounds(Vec2 origin, Vec2 dir, double size);
/// RayBounds' distance along an axis the ray does not move on.
inline constexpr double kRayBoundsNever = 1e300;

/// True when the segment a-b passes closer than `radius` to `center`.
bool SegmentHitsCircle(Vec2 a, Vec2 b, Vec2 center, double radius);

}  // namespace dcada::sim
