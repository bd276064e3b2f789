#pragma once

#include "common/sim/sensors.h"

namespace dcada::sim {

/// The most rays CastRays takes in one call (a sensor's sweep goes in chunks of this size).
inline constexpr int kRayChunk = 16;

/// CastRay for n <= kRayChunk rays from one origin, side by side: one vector lane per ray
/// (directions dx[j], dy[j]), every circle of the scene broadcast to all lanes in CastRay's
/// order, with RayBounds' and RayCircle's arithmetic. out[j] has the bits of
/// CastRay(scene, origin, {dx[j], dy[j]}, max_dist) (sim_ray_kernel_test).
void CastRays(const Scene& scene, Vec2 origin, const double* dx, const double* dy, int n,
              double max_dist, double* out);

}  // namespace dcada::sim
