#pragma once

#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "common/core/rng.h"
#include "common/sim/params.h"
#include "common/sim/world_state.h"

namespace dcada::sim {

/// A named episode counter for logs (e.g. {"delivered", 2}).
using NamedCounter = std::pair<std::string_view, double>;

/// The environment-specific part of a world: layout, events, team reward, task features.
/// Implementations are immutable; all episode data lives in WorldState.
class Task {
 public:
  virtual ~Task() = default;
  /// places robots, obstacles and targets from the episode's layout stream; clears task state
  virtual void Reset(core::Rng& layout, WorldState* state) const = 0;
  /// after motion and collision counting: task events, returns the team reward, sets success
  virtual double Update(EpisodeCounters before, WorldState* state) const = 0;
  /// writes the k task features of robot i
  virtual void Extra(const WorldState& state, int robot, float* out) const = 0;
  /// delivery ratio, rescue ratio or coverage, in [0, 1]
  virtual double Progress(const WorldState& state) const = 0;
  virtual std::vector<NamedCounter> Counters(const WorldState& state) const = 0;
  /// whether teammates appear as RGB targets (mapping has no other targets)
  virtual bool RgbSeesTeammates() const { return false; }
  virtual double world_size() const = 0;
};

std::unique_ptr<Task> MakeWarehouseTask(const CommonParams& common, const WarehouseParams& p);
std::unique_ptr<Task> MakeSearchRescueTask(const CommonParams& common, const SearchRescueParams& p);
std::unique_ptr<Task> MakeMappingTask(const CommonParams& common, const MappingParams& p);

/// Shared layout helpers for the tasks.
namespace internal {
/// true when a disk at p of radius r overlaps any circle (with extra clearance)
bool OverlapsAny(Vec2 p, double r, const std::vector<Circle>& circles, double clearance);
/// samples a point uniformly in [lo, hi]^2 that satisfies `ok`; after `tries` failures the
/// last sample is returned (the layout stays deterministic)
template <typename Ok>
Vec2 SamplePoint(core::Rng& rng, double lo, double hi, Ok ok, int tries = 1000) {
  Vec2 p;
  for (int i = 0; i < tries; ++i) {
    p = {rng.Uniform(lo, hi), rng.Uniform(lo, hi)};
    if (ok(p)) return p;
  }
  return p;
}
/// a 2x2 formation of the team around `centre` (spacing apart), each robot perturbed
/// uniformly by up to `jitter` per axis and given a random heading
void SpawnFormation(core::Rng& rng, Vec2 centre, double spacing, double jitter, WorldState* s);
/// robot i near the centre of quadrant i, offset uniformly by up to `jitter` per axis, clear of
/// the obstacles (0.05 between disks), with a random heading
void SpawnQuadrants(core::Rng& rng, double world_size, double jitter, double robot_radius,
                    WorldState* s);
/// the time feature of `extra` in [0, 1]: time remaining (T - t) / T or elapsed t / T
inline float TimeFraction(const WorldState& s, const CommonParams& common) {
  const int t = common.time_feature == TimeFeature::kRemaining ? common.horizon - s.t : s.t;
  return static_cast<float>(t) / static_cast<float>(common.horizon);
}
}  // namespace internal

}  // namespace dcada::sim
