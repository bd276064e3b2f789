#include "common/sim/task.h"

#include <algorithm>
#include <array>
#include <numbers>

namespace dcada::sim {

namespace internal {
bool OverlapsAny(Vec2 p, double r, const std::vector<Circle>& circles, double clearance) {
  return std::any_of(circles.begin(), circles.end(), [&](const Circle& c) {
    const double reach = r + c.r + clearance;
    return (p - Vec2{c.x, c.y}).SquaredNorm() < reach * reach;
  });
}

void SpawnFormation(core::Rng& rng, Vec2 centre, double spacing, double jitter, WorldState* s) {
  const double h = spacing / 2.0;
  const std::array<Vec2, kNumRobots> offsets = {Vec2{-h, -h}, Vec2{h, -h}, Vec2{-h, h}, Vec2{h, h}};
  for (std::size_t i = 0; i < kNumRobots; ++i) {
    auto& robot = s->robots[i];
    robot.pos =
        centre + offsets[i] + Vec2{rng.Uniform(-jitter, jitter), rng.Uniform(-jitter, jitter)};
    robot.heading = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  }
}

void SpawnQuadrants(core::Rng& rng, double world_size, double jitter, double robot_radius,
                    WorldState* s) {
  const double q = world_size / 4.0;
  const std::array<Vec2, kNumRobots> centres = {Vec2{q, q}, Vec2{3 * q, q}, Vec2{q, 3 * q},
                                                Vec2{3 * q, 3 * q}};
  for (std::size_t i = 0; i < kNumRobots; ++i) {
    const Vec2 c = centres[i];
    auto& robot = s->robots[i];
    robot.pos =
        SamplePoint(rng, -jitter, jitter,
                    [&](Vec2 d) { return !OverlapsAny(c + d, robot_radius, s->obstacles, 0.05); }) +
        c;
    robot.heading = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  }
}
}  // namespace internal

}  // namespace dcada::sim
