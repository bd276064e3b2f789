#include "common/sim/geometry.h"

#include <algorithm>
#include <numbers>

namespace dcada::sim {

double WrapAngle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

double RayCircle(Vec2 origin, Vec2 dir, Vec2 center, double radius, double max_dist) {
  // solve |origin + t dir - center| = radius for the smallest t >= 0
  const Vec2 m = origin - center;
  const double power = RayCirclePower(m, radius);
  if (power <= 0.0) return 0.0;  // origin inside the circle
  return RayCircleHit(m, power, dir, max_dist);
}

bool SegmentHitsCircle(Vec2 a, Vec2 b, Vec2 center, double radius) {
  const Vec2 ab = b - a;
  const double len2 = ab.SquaredNorm();
  double t = len2 > 0.0 ? (center - a).Dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 closest = a + ab * t;
  return (closest - center).SquaredNorm() < radius * radius;
}

}  // namespace dcada::sim
