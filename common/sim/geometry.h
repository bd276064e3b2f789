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

/// Wraps an angle to (-pi, pi].
double WrapAngle(double a);

/// Distance along the unit direction `dir` from `origin` to the first intersection with the
/// circle, 0 if the origin is inside it, or `max_dist` when the ray misses within max_dist.
double RayCircle(Vec2 origin, Vec2 dir, Vec2 center, double radius, double max_dist);

/// Distance from `origin` (inside the square [0, size]^2) along `dir` to its boundary.
double RayBounds(Vec2 origin, Vec2 dir, double size);

/// True when the segment a-b passes closer than `radius` to `center`.
bool SegmentHitsCircle(Vec2 a, Vec2 b, Vec2 center, double radius);

}  // namespace dcada::sim
