// The sensors' ray casting with one lane per ray (docs/PERFORMANCE.md §Ray casting). Built with
// -fno-math-errno (common/sim/CMakeLists.txt) so that the compiler may vectorise std::sqrt: the
// flag changes no value, only that a negative argument no longer sets errno.
#include "common/sim/ray_kernel.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/sim/geometry.h"

namespace dcada::sim {
namespace {

// one circle for every lane: inside it every ray has length 0, otherwise RayCircleHit per lane
void CircleLanes(Vec2 origin, const Circle& circle, const double* dx, const double* dy, int n,
                 double* d) {
  const Vec2 m = origin - Vec2{circle.x, circle.y};
  const double power = RayCirclePower(m, circle.r);
  if (power <= 0.0) {
    std::fill(d, d + n, 0.0);
    return;
  }
  for (int j = 0; j < n; ++j) d[j] = RayCircleHit(m, power, {dx[j], dy[j]}, d[j]);
}

}  // namespace

void CastRays(const Scene& scene, Vec2 origin, const double* dx, const double* dy, int n,
              double max_dist, double* out) {
  if (n < 0 || n > kRayChunk) {
    throw std::invalid_argument("CastRays: at most " + std::to_string(kRayChunk) +
                                " rays per call, got " + std::to_string(n));
  }
  for (int j = 0; j < n; ++j) {
    out[j] = std::min(max_dist, RayBounds(origin, {dx[j], dy[j]}, scene.world_size));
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
