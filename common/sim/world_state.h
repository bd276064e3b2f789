#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/core/rng.h"
#include "common/sim/geometry.h"
#include "common/sim/params.h"

namespace dcada::sim {

/// Joint action of the team: robot i's command in actions[i], each component in [-1, 1].
using Action = std::array<float, kActionDim>;
using JointAction = std::array<Action, kNumRobots>;

struct RobotState {
  Vec2 pos;
  Vec2 vel;  ///< velocity actually applied in the last step (0 if the move was rejected)
  double heading = 0.0;  ///< sensors point along the heading: the direction of the last command
  int carrying = -1;     ///< warehouse: index of the carried package, -1 when empty
};

enum class TargetKind { kPackage, kDropoff, kVictim, kPointOfInterest };

struct Target {
  TargetKind kind = TargetKind::kPackage;
  Vec2 pos;
  double radius = 0.0;
  bool active = true;   ///< visible and pending (not picked up / not rescued)
  bool found = false;   ///< search and rescue: a robot came within the detection radius
  double health = 1.0;  ///< search and rescue: decays each step (from health_initial)
};

/// Event counters of an episode; each environment uses its own subset.
struct EpisodeCounters {
  int delivered = 0;
  int picked_up = 0;
  int collisions = 0;
  int found = 0;
  int rescued = 0;
  int rejected_moves = 0;
  double health_rescued = 0.0;  ///< summed health of victims at rescue time
  double coverage = 0.0;        ///< mapping: explored ratio; search and rescue: coarse coverage
};

/// A candidate RGB target: position, radius (for occlusion) and class feature.
struct VisualTarget {
  Vec2 pos;
  double radius = 0.0;
  float cls = 0.0F;
};

/// Per-robot ring buffer of past observations for the sensing-delay stress condition.
struct DelayLine {
  std::vector<float> buffer;  ///< (delay + 1) observations
  int head = 0;               ///< slot of the newest observation
};

/// The mutable state of one episode (MuJoCo style: the World is the model, this is the data).
struct WorldState {
  std::uint64_t seed = 0;
  int t = 0;
  bool done = false;
  bool success = false;
  double episode_return = 0.0;
  std::array<RobotState, kNumRobots> robots;
  std::vector<Circle> obstacles;  ///< fixed and random obstacles of this episode
  std::vector<Target> targets;
  EpisodeCounters counters;
  std::vector<std::uint8_t> grid;  ///< explored cells (mapping fine grid, rescue coarse grid)
  int grid_explored = 0;
  int grid_explorable = 0;
  std::array<bool, kNumRobots*(kNumRobots - 1) / 2> in_contact{};
  std::array<core::Rng, kNumRobots> sensor_rng;
  std::array<core::Rng, kNumRobots> stress_rng;
  std::array<DelayLine, kNumRobots> delay;
  /// observations of the current step: robot i at [i * obs_dim, (i + 1) * obs_dim)
  std::vector<float> obs;
  /// scratch buffers of observation assembly (kept here so that World stays stateless)
  std::vector<float> scratch_clean;
  std::vector<float> scratch_rays;
  std::vector<VisualTarget> scratch_visual;
  std::vector<Circle> scratch_lidar_targets;
};

/// What one joint step returns.
struct StepResult {
  double reward = 0.0;
  bool done = false;
  bool success = false;
};

}  // namespace dcada::sim
