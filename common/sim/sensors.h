#pragma once

#include <array>
#include <vector>

#include "common/core/rng.h"
#include "common/sim/params.h"
#include "common/sim/world_state.h"

namespace dcada::sim {

/// Precomputed ray directions of one robot's sensor suite (relative to its heading).
struct SensorGeometry {
  SensorSuite suite;
  std::vector<Vec2> lidar_dirs;  ///< native rays over 360 degrees
  std::vector<Vec2> depth_dirs;  ///< kDepthOut rays at the centres of equal bins of the FOV
  double half_fov = 0.0;         ///< radians
};

SensorGeometry MakeSensorGeometry(const SensorSuite& suite);

/// What a sensor ray can hit.
struct Scene {
  double world_size = 0.0;
  const std::vector<Circle>* obstacles = nullptr;
  /// other robots as circles (empty when they are invisible to range sensors)
  std::array<Circle, kNumRobots - 1> robots{};
  int num_robots = 0;
  /// task targets as circles (LiDAR only, when the world says so), or nullptr
  const std::vector<Circle>* targets = nullptr;
};

/// Distance from `origin` along `dir` to the first obstacle, robot, target or wall, capped at
/// max_dist. One ray at a time: the sensors cast their sweeps with CastRays (ray_kernel.h), which
/// gives each ray these bits; this is its reference.
double CastRay(const Scene& scene, Vec2 origin, Vec2 dir, double max_dist);

/// Linear resampling of `native` rays spread over 360 degrees to kLidarOut rays (circular).
void ResampleRays(const std::vector<float>& native, float* out);

/// The three sensor segments of one robot's observation. Each writes exactly its segment:
/// lidar kLidarOut, rgb kRgbOut, depth kDepthOut values; missing modalities get the neutral fill.
void SenseLidar(const SensorGeometry& g, const Scene& scene, const RobotState& robot,
                double noise_std, core::Rng& rng, std::vector<float>* scratch, float* out);
void SenseDepth(const SensorGeometry& g, const Scene& scene, const RobotState& robot,
                double depth_range, double noise_std, core::Rng& rng, float* out);

/// Up to kRgbTargets visible targets, nearest first, 4 features each:
/// [proximity = 1 - d / depth_range, sin(bearing), cos(bearing), class]; empty slots are 0.
/// A target is visible inside the FOV and range when no obstacle blocks the line of sight.
void SenseRgb(const SensorGeometry& g, const std::vector<Circle>& obstacles,
              const RobotState& robot, const std::vector<VisualTarget>& targets, double depth_range,
              double noise_std, core::Rng& rng, float* out);

inline constexpr float kLidarFill = 1.0F;
inline constexpr float kRgbFill = 0.0F;
inline constexpr float kDepthFill = 1.0F;

}  // namespace dcada::sim
