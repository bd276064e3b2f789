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

/// How an action becomes a velocity: in the robot's own frame (x forward, y left, rotated by its
/// heading) or in the world frame.
enum class ActionFrame { kRobot, kWorld };
/// What the observation's vel segment reports: the velocity actually applied (0 after a
/// rejected move, shortened by the bounds) or the commanded one.
enum class ObservedVelocity { kApplied, kCommanded };
/// The time feature of `extra`: (T - t) / T or t / T.
enum class TimeFeature { kRemaining, kElapsed };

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
  ActionFrame action_frame = ActionFrame::kRobot;
  double heading_min_speed = 0;  ///< the heading follows the velocity when its norm exceeds this
  double move_radius = 0;  ///< disk of a move's obstacle and bounds checks (0: the centre point)
  ObservedVelocity observed_velocity = ObservedVelocity::kApplied;
  double lidar_target_radius = 0;  ///< LiDAR sees pending task targets as circles (0: it does not)
  TimeFeature time_feature = TimeFeature::kRemaining;
  bool operator==(const CommonParams&) const = default;
};

/// Where the team starts: a 2x2 formation at the centre, or robot i near the centre of quadrant
/// i (W/4, H/4), (3W/4, H/4), (W/4, 3H/4), (3W/4, 3H/4).
enum class Spawn { kCentre, kQuadrant };
/// The warehouse's `extra` features after the carrying flag.
enum class WarehouseExtra {
  kGoalSummary,  ///< vector to the current target in the robot's frame, delivery ratio, time
  kZoneVectors,  ///< world-frame vector to each of the two drop-off zones over the world size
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
  WarehouseExtra extra = WarehouseExtra::kGoalSummary;
  double package_area_margin = 0;     ///< packages are drawn in [margin, size - margin]^2
  double package_clearance = 0;       ///< gap between a package's disk and a shelf's
  bool packages_avoid_zones = true;   ///< no package in (or near) a drop-off zone
  bool packages_avoid_robots = true;  ///< no package within 2 pickup radii of a robot's start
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
  double health_initial = 0;  ///< a victim's health at the start (its RGB class is the ratio)
  double health_decay = 0;    ///< health lost per step, floored at 0
  double coverage_cell = 0;   ///< coarse-grid cell size for the coverage term
  double spawn_spacing = 0;   ///< robots start in a 2x2 formation at the centre
  double spawn_jitter = 0;
  double clear_radius = 0;  ///< no debris within this distance of the centre (0: no such rule)
  int success_rescued = 0;
  Spawn spawn = Spawn::kCentre;
  double debris_area_margin = 0;  ///< debris centres in [margin, size - margin]^2 (0: the radius)
  bool debris_disjoint = true;    ///< debris circles keep 0.2 apart
  double victim_area_margin = 0;  ///< victims are drawn in [margin, size - margin]^2
  double victim_clearance = 0;    ///< gap between a victim's disk and a debris circle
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
  Spawn spawn = Spawn::kCentre;
  /// explored area per step: the cells whose centre is within sensing_radius (disk), or the
  /// square block of cells sensing_radius / cell_size cells each side of the robot's own cell
  bool explore_block = false;
  bool coverage_counts_obstacle_cells = false;  ///< coverage over all cells, obstacles included
  int num_random_obstacles = 0;                 ///< drawn per episode, beside the fixed ones
  double random_obstacle_min_radius = 0;
  double random_obstacle_max_radius = 0;
  int num_points_of_interest = 0;  ///< targets for the cameras and LiDAR, drawn per episode
  double poi_radius = 0;
  double random_area_margin = 0;   ///< random obstacles and points in [margin, size - margin]^2
  bool rgb_sees_teammates = true;  ///< teammates are RGB targets (beside the points)
  bool operator==(const MappingParams&) const = default;
};

/// Everything that defines one world; immutable once a World is built from it.
struct EnvParams {
  EnvKind kind = EnvKind::kMapping;
  /// the preset the parameters come from (configs/envs/: "default", "paper"); checkpoints
  /// record it
  std::string world = "default";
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
