#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/sim/params.h"
#include "common/sim/sensors.h"
#include "common/sim/task.h"
#include "common/sim/world_state.h"

namespace dcada::sim {

/// One environment with its team's sensor suites and stress condition: the immutable model.
/// Episodes live in WorldState; Reset and Step are const functions of (model, state), so one
/// World can drive any number of episodes, on any thread, each with its own state.
class World {
 public:
  World(const EnvParams& params, const TeamSensors& sensors, const StressParams& stress);

  const EnvParams& params() const { return params_; }
  const TeamSensors& sensors() const { return sensors_; }
  const StressParams& stress() const { return stress_; }
  const ObsLayout& layout() const { return layout_; }
  int obs_dim() const { return layout_.dim(); }
  int horizon() const { return params_.common.horizon; }

  /// Starts the episode of `seed` (every random draw of the episode derives from it) and writes
  /// the first observations to state->obs.
  void Reset(std::uint64_t seed, WorldState* state) const;

  /// Advances all robots by one step; unless the episode ended, writes the next observations.
  /// Actions are clipped to [-1, 1]. Stepping a finished episode is a logic error (throws).
  StepResult Step(const JointAction& actions, WorldState* state) const;

  /// robot i's current observation (obs_dim floats)
  const float* Observation(const WorldState& state, int robot) const {
    return state.obs.data() + static_cast<std::ptrdiff_t>(robot) * obs_dim();
  }

  double Progress(const WorldState& state) const { return task_->Progress(state); }
  std::vector<NamedCounter> Counters(const WorldState& state) const {
    return task_->Counters(state);
  }

 private:
  void Move(const JointAction& actions, WorldState* s) const;
  void CountCollisions(WorldState* s) const;
  void Observe(WorldState* s, bool first) const;
  void SenseClean(WorldState* s, int robot, float* out) const;

  EnvParams params_;
  TeamSensors sensors_;
  StressParams stress_;
  ObsLayout layout_;
  std::unique_ptr<Task> task_;
  std::array<SensorGeometry, kNumRobots> geometry_;
};

}  // namespace dcada::sim
