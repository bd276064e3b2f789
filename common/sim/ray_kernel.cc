// The sensors' ray casting with one lane per ray (docs/PERFORMANCE.md §Ray casting). Built with
// -fno-math-errno (common/sim/CMakeLists.txt) so that the compiler may vectorise std::sqrt: the
// flag changes no value, only that a negative argument no longer sets errno.
#include "common/sim/ray_kernel.h"

#include "common/sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dcada::sim {
namespace {

// RayCircle for every lane: inside the circle the ray has length 0; a lane that points away or
// misses keeps its distance; otherwise the nearer of the hit and the distance so far
void CircleLanes(Vec2 origin, const Circle& circle, const double* dx, const double* dy, int n,
                 double* d) {
  const Vec2 m = origin - Vec2{circle.x, circle.y};
  const double c = MulAdd(-circle.r, circle.r, MulAdd(m.x, m.x, m.y * m.y));
  if (c <= 0.0) {
    std::fill(d, d + n, 0.0);
    return;
  }
  for (int j = 0; j < n; ++j) {
    const double b = MulAdd(m.y, dy[j], m.x * dx[j]);  // RayCircle's arithmetic throughout
    const double disc = MulAdd(b, b, -c);
    const double t = -b - std::sqrt(disc);  // NaN where disc < 0, and then not taken
    const double hit = std::min(t, d[j]);
    d[j] = (b > 0.0 || disc < 0.0) ? d[j] : hit;
  }
}

}  // namespace

void CastRays(const Scene& scene, Vec2 origin, const double* dx, const double* dy, int n,
              double max_dist, double* out) {
  if (n < 0 || n > kRayChunk) {
    throw std::invalid_argument("CastRays: at most " + std::to_string(kRayChunk) +
                                " rays per call, got " + std::to_string(n));
  }
  // RayBounds for every lane (both quotients computed, the one the direction picks kept)
  const double size = scene.world_size;
  for (int j = 0; j < n; ++j) {
    const double up_x = (size - origin.x) / dx[j];
    const double down_x = -origin.x / dx[j];
    const double up_y = (size - origin.y) / dy[j];
    const double down_y = -origin.y / dy[j];
    const double tx = dx[j] > 0.0 ? up_x : (dx[j] < 0.0 ? down_x : kRayBoundsNever);
    const double ty = dy[j] > 0.0 ? up_y : (dy[j] < 0.0 ? down_y : kRayBoundsNever);
    out[j] = std::min(max_dist, std::max(0.0, std::min(tx, ty)));
  }
  for (const Circle& c : *scene.obstacles) CircleLanes(origin, c, dx, dy, n, out);
  for (int k = 0; k < scene.num_robots; ++k) {
    CircleLanes(origin, scene.robots[static_cast<std::size_t>(k)], dx, dy, n, out);
  }
  if (scene.targets != nullptr) {
    for (const Circle& c : *scene.targets) CircleLanes(origin, c, dx, dy, n, out);
  }
}

}  // namespace dcada::sim
