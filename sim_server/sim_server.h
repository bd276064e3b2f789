#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/protocol/messages.h"
#include "common/sim/params.h"
#include "common/sim/world.h"

namespace dcada::simserver {

/// What the simulator server counted; every dropped message is counted under one reason.
struct SimServerStats {
  std::uint64_t rollouts_started = 0;
  std::uint64_t rollouts_reported = 0;
  std::uint64_t steps = 0;
  std::uint64_t dropped_unknown_robot = 0;  ///< an action from a robot index outside [0, N)
  std::uint64_t dropped_wrong_rollout = 0;  ///< an action or start for no / another rollout
  std::uint64_t dropped_step_mismatch = 0;  ///< an action for another step than the current one
  std::uint64_t dropped_duplicate = 0;      ///< a second action of a robot for the same step
  std::uint64_t dropped_malformed = 0;      ///< a non-finite action or a start with max_steps < 1
  std::uint64_t preempted = 0;              ///< rollouts abandoned for a newer RolloutStart
  std::uint64_t fallback_actions = 0;       ///< missing actions replaced by StepWithFallback
  std::uint64_t dropped() const;
};

/// The simulator server as a message-driven state machine (no I/O, no clock, no threads).
/// It owns the world model and the current rollout's state. On a RolloutStart it resets the
/// world from the episode seed and sends each robot only its own observation; once it has the
/// four actions of the current step it steps the world; when the episode ends or max_steps
/// steps have run it sends a RolloutReport to the coordinator. Unexpected messages are counted
/// and dropped.
class SimServer {
 public:
  /// Throws std::invalid_argument when the observation does not fit protocol::kMaxObsDim.
  SimServer(const sim::EnvParams& env, const sim::TeamSensors& sensors,
            const sim::StressParams& stress);

  /// Starts a rollout: ids must increase; a newer id preempts an unfinished rollout.
  void Handle(const protocol::RolloutStart& start, protocol::Outbox* out);
  /// One robot's action for the current step.
  void Handle(const protocol::Action& action, protocol::Outbox* out);
  /// What the transport edge calls when a step's actions did not all arrive in time: each
  /// missing action becomes zero, or (hold) the robot's previous action of this rollout (zero at
  /// its first step), and the world steps. Does nothing when no rollout is running.
  void StepWithFallback(bool hold, protocol::Outbox* out);
  /// The step the running rollout waits for (its current t).
  int step() const { return state_.t; }
  /// How many of the current step's actions have arrived.
  int actions_received() const { return num_received_; }
  /// Whether robot r's action for the current step has arrived.
  bool has_action(int r) const { return received_[static_cast<std::size_t>(r)]; }

  const sim::World& world() const { return world_; }
  const sim::WorldState& state() const { return state_; }
  /// Whether a rollout is running (waiting for actions).
  bool active() const { return active_; }
  const SimServerStats& stats() const { return stats_; }

 private:
  void SendObservations(protocol::Outbox* out);
  void SendReport(protocol::Outbox* out);

  sim::World world_;
  sim::WorldState state_;
  SimServerStats stats_;
  bool active_ = false;
  bool started_any_ = false;
  protocol::RolloutStart rollout_;
  void Advance(protocol::Outbox* out);

  sim::JointAction actions_{};
  sim::JointAction previous_{};  // each robot's last applied action of this rollout
  std::array<bool, sim::kNumRobots> received_{};
  int num_received_ = 0;
  double discount_ = 1.0;    // gamma^t of the next reward
  double discounted_ = 0.0;  // sum_t gamma^t r_t so far
  double prefix_ = 0.0;      // discounted return at prefix_steps
};

}  // namespace dcada::simserver
