#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dcada::sim {

inline constexpr int kNumRobots = 4;
inline constexpr int kActionDim = 2;
inline constexpr int kLidarOut = 16;   ///< LiDAR segment length after resampling
inline constexpr int kRgbTargets = 8;  ///< targets encoded in the RGB segment
inline constexpr int kRgbFeatures = 4;
inline constexpr int kRgbOut = kRgbTargets * kRgbFeatures;
inline constexpr int kDepthOut = 16;

enum class EnvKind { kWarehouse, kSearchRescue, kMapping };

/// Command-line and config name of an environment: warehouse, search_rescue, mapping.
std::string_view EnvName(EnvKind kind);
/// Parses an environment name; returns false when it is not one of the three.
bool ParseEnvName(std::string_view name, EnvKind* kind);
/// Number of task features k in the `extra` segment: 5, 3, 2.
int ExtraDim(EnvKind kind);

struct Circle {
  double x = 0.0;
  double y = 0.0;
  double r = 0.0;
  bool operator==(const Circle&) const = default;
};

/// One robot's sensor suite (a row of the heterogeneity table).
struct SensorSuite {
  bool has_lidar = true;
  double lidar_range = 5.0;
  int lidar_rays = 16;  ///< native ray count: 8, 16, 24 or 32
  bool has_rgb = true;
  bool has_depth = true;
  double fov_deg = 60.0;  ///< camera field of view (RGB and depth share it)
  bool operator==(const SensorSuite&) const = default;
};

using TeamSensors = std::array<SensorSuite, kNumRobots>;

/// Observation-stress condition applied on top of the sensors (docs/SIMULATOR.md §Stress).
struct StressParams {
  std::string name = "clean";
  double noise_std = 0.0;     ///< Gaussian noise added to every feature
  double dropout_prob = 0.0;  ///< probability that a feature is replaced by 0
  int delay_steps = 0;        ///< the robot sees the observation from this many steps earlier
  bool operator==(const StressParams&) const = default;
};

/// Parameters common to the three worlds. The shipped values live in configs/envs/*.pbtxt
/// (embedded in every binary); the zeros here are placeholders, not defaults.
struct CommonParams {
  int horizon = 0;
  double dt = 0;
  double max_speed = 0;            ///< velocity command = action * max_speed (per axis)
  double robot_radius = 0;         ///< a move whose disk would overlap an obstacle is rejected
  double collision_radius = 0;     ///< robot-robot distance below which a collision event fires
  double depth_range = 0;          ///< normalisation of depth rays and RGB target distances
  double lidar_noise_std = 0;      ///< per-ray Gaussian noise on normalised LiDAR
  double depth_noise_std = 0;      ///< per-ray Gaussian noise on normalised depth
  double rgb_noise_std = 0;        ///< noise on RGB proximity features of visible targets
  bool lidar_sees_robots = false;  ///< other robots are circles of robot_radius for LiDAR/depth
  bool operator==(const CommonParams&) const = default;
};

struct WarehouseParams {
  double world_size = 0;
  std::vector<Circle> shelves;        ///< fixed circular shelving units
  std::vector<Circle> dropoff_zones;  ///< two zones near opposing sides
  int num_packages = 0;
  double pickup_radius = 0;
  double package_radius = 0;  ///< size of a package for placement and RGB
  double spawn_jitter = 0;    ///< bounded perturbation around each quadrant centre
  int success_delivered = 0;
  /// packages farther than this from a robot are absent from its goal summary (it must find
  /// them with its sensors); the drop-off zone is always given while carrying
  double goal_summary_radius = 0;
  bool operator==(const WarehouseParams&) const = default;
};

struct SearchRescueParams {
  double world_size = 0;
  int num_debris = 0;
  double debris_min_radius = 0;
  double debris_max_radius = 0;
  int num_victims = 0;
  double detection_radius = 0;
  double rescue_radius = 0;
  double health_decay = 0;   ///< health lost per step, from 1.0, floored at 0
  double coverage_cell = 0;  ///< coarse-grid cell size for the coverage term
  double spawn_spacing = 0;  ///< robots start in a 2x2 formation at the centre
  double spawn_jitter = 0;
  double clear_radius = 0;  ///< no debris within this distance of the spawn centre
  int success_rescued = 0;
  bool operator==(const SearchRescueParams&) const = default;
};

struct MappingParams {
  double world_size = 0;
  double cell_size = 0;           ///< grid resolution
  double sensing_radius = 0;      ///< cells whose centre is within this of a robot are explored
  std::vector<Circle> obstacles;  ///< fixed pillars
  double spawn_spacing = 0;       ///< robots start in a 2x2 formation at the centre
  double spawn_jitter = 0;
  double success_coverage = 0;
  bool operator==(const MappingParams&) const = default;
};

/// Everything that defines one world; immutable once a World is built from it.
struct EnvParams {
  EnvKind kind = EnvKind::kMapping;
  CommonParams common;
  WarehouseParams warehouse;         ///< used when kind == kWarehouse
  SearchRescueParams search_rescue;  ///< used when kind == kSearchRescue
  MappingParams mapping;             ///< used when kind == kMapping
  bool operator==(const EnvParams&) const = default;
};

/// Fixed observation layout o = [pos(2), vel(2), extra(k), lidar(16), rgb(32), depth(16)].
struct ObsLayout {
  EnvKind kind = EnvKind::kMapping;
  int extra_dim = 2;
  int pos_offset() const { return 0; }
  int vel_offset() const { return 2; }
  int extra_offset() const { return 4; }
  int lidar_offset() const { return 4 + extra_dim; }
  int rgb_offset() const { return lidar_offset() + kLidarOut; }
  int depth_offset() const { return rgb_offset() + kRgbOut; }
  int dim() const { return depth_offset() + kDepthOut; }

  static ObsLayout For(EnvKind kind) { return ObsLayout{kind, ExtraDim(kind)}; }
  /// Canonical text, e.g. "mapping:pos@0+2,vel@2+2,extra@4+2,lidar@6+16,rgb@22+32,depth@54+16".
  std::string Describe() const;
  /// FNV-1a 64 of Describe(); stored in checkpoints.
  std::uint64_t Hash() const;
};

}  // namespace dcada::sim
