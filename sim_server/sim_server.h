#pragma once

#include <array>
#include <cstdint>
#include <optional>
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
  std::uint64_t steps = 0;       ///< joint steps, summed over the worlds of each batch
  std::uint64_t batches = 0;     ///< groups of rollouts started
  std::uint64_t lock_steps = 0;  ///< steps of the live worlds (one observation-action round trip)
  std::uint64_t dropped_unknown_robot = 0;  ///< an action from a robot index outside [0, N)
  std::uint64_t dropped_wrong_rollout = 0;  ///< an action or start for no / another rollout
  std::uint64_t dropped_step_mismatch = 0;  ///< an action for another step than the current one
  std::uint64_t dropped_duplicate = 0;      ///< a second action of a robot for the same step
  std::uint64_t dropped_malformed = 0;      ///< a non-finite action or a start with max_steps < 1
  std::uint64_t dropped_capacity = 0;       ///< a start beyond protocol::kMaxBatch live worlds
  std::uint64_t fallback_actions =
      0;  ///< missing actions (robot x world) replaced by StepWithFallback
  std::uint64_t observations_resent = 0;  ///< ResendObservations: one per robot and resend
  /// a robot's action again for a step it had answered (the answer to a resent observation):
  /// harmless, not dropped
  std::uint64_t repeated_actions = 0;
  std::uint64_t dropped() const;
};

/// The first non-finite action value received for a live world: a policy that output NaN or
/// an infinity. The machine drops the action (counted as malformed); the transport edge fails
/// the run with Describe().
struct NonFiniteAction {
  int robot = 0;
  int step = 0;               ///< the world's own step (0: its first)
  std::uint32_t rollout = 0;  ///< the rollout id of that world
  float value = 0.0F;         ///< the value itself (nan, inf or -inf)
  /// "robot 2 sent a non-finite action (nan) at step 7 of rollout 12"
  std::string Describe() const;
  bool operator==(const NonFiniteAction&) const = default;
};

/// The simulator server as a message-driven state machine (no I/O, no clock, no threads).
/// It owns the world model and up to protocol::kMaxBatch live worlds, stepped side by side.
/// Once it has every RolloutStart of a group it resets one world per rollout from its episode
/// seed; the new worlds join the live ones at the next step. Each step it sends each robot one
/// message with only its own observation in every live world (one row per world, in rollout
/// order); once it has the four robots' actions it steps every live world; a world whose
/// episode ended or that has run its max_steps steps is reported to the coordinator
/// (RolloutReport) and leaves. Unexpected messages are counted and dropped.
class SimServer {
 public:
  /// Throws std::invalid_argument when the observation does not fit protocol::kMaxObsDim.
  SimServer(const sim::EnvParams& env, const sim::TeamSensors& sensors,
            const sim::StressParams& stress);

  /// One rollout of a group: group (batch) ids and rollout ids increase; a group's worlds start
  /// once all its rollouts are there.
  void Handle(const protocol::RolloutStart& start, protocol::Outbox* out);
  /// One robot's actions for the current step (one per live world).
  void Handle(const protocol::Action& action, protocol::Outbox* out);
  /// What the transport edge calls when a step's actions did not all arrive in time: each
  /// missing robot's actions become zero, or (hold) its previous action in each world (zero at
  /// the world's first step), and the worlds step. Does nothing when no batch is running.
  void StepWithFallback(bool hold, protocol::Outbox* out);
  /// What the transport edge calls when a step's actions are late (a sample lost on a
  /// best-effort world channel): the current step's observations again, to each robot whose
  /// actions have not arrived. Does nothing when no batch is running.
  void ResendObservations(protocol::Outbox* out);
  /// The step the live worlds wait for (steps are numbered from 0 over the server's life; a
  /// world's own step count is its state's t).
  int step() const { return t_; }
  /// How many robots' actions of the current step have arrived.
  int actions_received() const { return num_received_; }
  /// Whether robot r's actions for the current step have arrived.
  bool has_action(int r) const { return received_[static_cast<std::size_t>(r)]; }

  const sim::World& world() const { return world_; }
  /// The number of live worlds, and world k's state (k < live(), rollout order).
  int live() const { return static_cast<int>(live_.size()); }
  const sim::WorldState& state(int k = 0) const;
  /// Whether worlds are running (waiting for actions).
  bool active() const { return !live_.empty(); }
  const SimServerStats& stats() const { return stats_; }
  /// The first action with a NaN or infinite value for the current step's live worlds, if any
  /// arrived (kept for the server's life).
  const std::optional<NonFiniteAction>& first_non_finite() const { return first_non_finite_; }

 private:
  /// One rollout of the batch: its start, its world and its running sums.
  struct Slot {
    protocol::RolloutStart start;
    sim::WorldState state;
    double discount = 1.0;    // gamma^t of the next reward
    double discounted = 0.0;  // sum_t gamma^t r_t so far
    double prefix = 0.0;      // discounted return at prefix_steps
    std::array<sim::Action, sim::kNumRobots> actions{};
    std::array<sim::Action, sim::kNumRobots> previous{};  // last applied actions of this world
  };

  void Join(protocol::Outbox* out);
  void Advance(protocol::Outbox* out);
  void SendObservations(protocol::Outbox* out);
  void SendObservation(int robot, protocol::Outbox* out);
  void SendReport(const Slot& slot, protocol::Outbox* out);

  sim::World world_;
  SimServerStats stats_;
  std::optional<NonFiniteAction> first_non_finite_;
  std::vector<Slot> slots_;   // kMaxBatch, reused
  std::vector<int> free_;     // slots not in use
  std::vector<int> live_;     // slots of the running worlds, in rollout order
  std::vector<int> group_;    // slots of the group being collected
  std::vector<int> joining_;  // slots of a complete group, joining at the next step
  bool collecting_ = false;   // a group's starts are arriving
  bool started_any_ = false;
  std::uint32_t batch_id_ = 0;  // the newest group (being collected or started)
  std::int32_t batch_size_ = 0;
  std::uint32_t last_rollout_ = 0;  // the newest rollout id accepted
  int t_ = 0;
  bool resent_ = false;  // observations were resent: repeated answers are expected
  std::array<bool, sim::kNumRobots> received_{};
  int num_received_ = 0;
};

}  // namespace dcada::simserver
