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
  const double b = MulAdd(m.y, dir.y, m.x * dir.x);
  const double c = MulAdd(-radius, radius, MulAdd(m.x, m.x, m.y * m.y));
  if (c <= 0.0) return 0.0;  // origin inside the circle
  if (b > 0.0) return max_dist;
  const double disc = MulAdd(b, b, -c);
  if (disc < 0.0) return max_dist;
  const double t = -b - std::sqrt(disc);
  return std::min(t, max_dist);
}

double RayBounds(Vec2 origin, Vec2 dir, double size) {
  double tx = kRayBoundsNever;
  double ty = kRayBoundsNever;
  if (dir.x > 0.0) tx = (size - origin.x) / dir.x;
  if (dir.x < 0.0) tx = -origin.x / dir.x;
  if (dir.y > 0.0) ty = (size - origin.y) / dir.y;
  if (dir.y < 0.0) ty = -origin.y / dir.y;
  return std::max(0.0, std::min(tx, ty));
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
