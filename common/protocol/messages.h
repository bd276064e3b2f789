#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <variant>
#include <vector>

#include "common/protocol/field_check.h"

/// The messages exchanged by the simulator server, the robot agents and the coordinator
/// (docs/DISTRIBUTED.md §Channels), defined once. Each struct maps 1:1 onto a DDS topic type:
/// fixed-width scalar fields, plus one bounded float array on the world channel's Observation and
/// the two floats of an Action. Team-channel types are scalar-only (checked below).
namespace dcada::protocol {

inline constexpr int kNumRobots = 4;
/// Capacity of Observation::values (the largest observation, warehouse, has 73 features).
inline constexpr int kMaxObsDim = 80;
/// The most rollouts one batch steps side by side (a batch of 1 is the sequential schedule).
inline constexpr int kMaxBatch = 16;
/// "No robot", "no candidate" or "no accepted candidate".
inline constexpr std::int32_t kNone = -1;

/// What a rollout is for (it decides which transform each robot uses and how it acts).
enum class Purpose : std::uint8_t {
  kNominal = 0,    ///< a logged episode with every robot's current phi, deterministic actions
  kBaseline = 1,   ///< DC-Ada: the decision's baseline, current phi of all robots
  kCandidate = 2,  ///< DC-Ada: robot `robot` uses phi + sigma * eps_candidate
  kGradient = 3,   ///< local fine-tuning: robots sample actions and record them
};

/// Which scalar of a finished rollout a RolloutReturn carries.
enum class ReturnKind : std::uint8_t {
  kTotal = 0,             ///< undiscounted return (DC-Ada evaluations)
  kDiscounted = 1,        ///< sum_t gamma^t r_t over the whole rollout (gradient rollouts)
  kDiscountedPrefix = 2,  ///< the same over the first prefix_steps steps (CRN baseline)
};

/// Small team-channel events.
enum class EventKind : std::uint8_t {
  kRunStart = 0,       ///< a new run: robots reset every per-run state
  kDecisionStart = 1,  ///< robot `robot` draws `count` candidate perturbations for `round`
  kPerturb = 2,        ///< random perturbation: every robot adds sigma * N(0, I) to its phi
  kRunEnd = 3,         ///< the budget is spent; nothing follows
  /// a consistent point of the run (docs/FAULTS.md §Checkpoints): nothing runs, no decision is
  /// open; every robot records its state as it is after this message (checkpoint `round`)
  kCheckpoint = 4,
};

// ---------------------------------------------------------------------------------------------
// world channel

/// coordinator -> simulator: one rollout of batch `batch_id`: reset a world with `episode_seed`
/// and run it for at most `max_steps`. The simulator starts the batch once it has all
/// `batch_size` starts of it, and steps its worlds side by side.
struct RolloutStart {
  std::uint32_t rollout_id = 0;
  std::uint64_t episode_seed = 0;
  std::int32_t max_steps = 0;
  std::int32_t prefix_steps = 0;  ///< report the discounted return after this many steps (0: no)
  double gamma = 1.0;             ///< discount of the discounted returns in the report
  std::uint32_t batch_id = 0;     ///< batches are numbered from 0 in sending order
  std::int32_t batch_size = 1;    ///< rollouts in the batch, in [1, kMaxBatch]
  bool operator==(const RolloutStart&) const = default;
};

/// simulator -> robot `robot` only: its own observation before step `step` in each live world of
/// batch `batch_id`. Row k (k < rows) belongs to rollout rollout_id[k] and holds `dim` floats at
/// values[k * dim ...]; rows are in rollout order, and a world that ended is no longer a row.
struct Observation {
  std::uint32_t batch_id = 0;
  std::int32_t step = 0;
  std::int32_t robot = 0;
  std::int32_t dim = 0;   ///< floats per row
  std::int32_t rows = 0;  ///< live worlds, in [1, kMaxBatch]
  std::array<std::uint32_t, kMaxBatch> rollout_id{};
  std::array<float, kMaxBatch * kMaxObsDim> values{};
  /// row k's observation (dim floats)
  const float* row(int k) const { return values.data() + static_cast<std::ptrdiff_t>(k) * dim; }
  float* row(int k) { return values.data() + static_cast<std::ptrdiff_t>(k) * dim; }
  bool operator==(const Observation&) const = default;
};

/// robot -> simulator: the robot's action for step `step` in each row of the observation it
/// answers (same rows, same order), each component in [-1, 1]: row k's at a[2k], a[2k + 1].
struct Action {
  std::uint32_t batch_id = 0;
  std::int32_t step = 0;
  std::int32_t robot = 0;
  std::int32_t rows = 0;
  std::array<std::uint32_t, kMaxBatch> rollout_id{};
  std::array<float, 2 * kMaxBatch> a{};
  bool operator==(const Action&) const = default;
};

// ---------------------------------------------------------------------------------------------
// team channel (coordinator -> all robots). `seq` numbers every team message of a run from 0 in
// sending order, so a robot can apply them in order whatever the transport does.

/// Names the next rollout before it starts.
struct RolloutAnnounce {
  std::uint32_t seq = 0;
  std::uint32_t rollout_id = 0;
  Purpose purpose = Purpose::kNominal;
  std::int32_t robot = kNone;      ///< the deciding robot (baseline, candidate), else kNone
  std::int32_t candidate = kNone;  ///< candidate index m (kCandidate), else kNone
  std::uint32_t round = 0;         ///< adaptation round (or nominal episode index)
  std::uint32_t repeat = 0;        ///< evaluation seed index s in [0, S)
  bool operator==(const RolloutAnnounce&) const = default;
};

/// The scalar return of a finished rollout (8 bytes of scalar feedback).
struct RolloutReturn {
  std::uint32_t seq = 0;
  std::uint32_t rollout_id = 0;
  Purpose purpose = Purpose::kNominal;
  ReturnKind kind = ReturnKind::kTotal;
  double value = 0.0;
  bool operator==(const RolloutReturn&) const = default;
};

/// The outcome of robot `robot`'s decision in `round`: the accepted candidate, or kNone.
struct DecisionResult {
  std::uint32_t seq = 0;
  std::uint32_t round = 0;
  std::int32_t robot = kNone;
  std::int32_t accepted = kNone;
  bool operator==(const DecisionResult&) const = default;
};

/// A small-integer event (see EventKind).
struct TeamEvent {
  std::uint32_t seq = 0;
  EventKind kind = EventKind::kRunStart;
  std::int32_t robot = kNone;
  std::uint32_t round = 0;
  std::int32_t count = 0;
  bool operator==(const TeamEvent&) const = default;
};

// ---------------------------------------------------------------------------------------------
// logger channel

/// simulator -> coordinator: the outcome of a finished rollout, scalars only.
struct RolloutReport {
  std::uint32_t rollout_id = 0;
  std::uint64_t episode_seed = 0;
  std::int32_t steps = 0;      ///< joint steps run
  std::int32_t max_steps = 0;  ///< the limit it ran under
  bool done = false;           ///< the episode ended (success or horizon), not cut at max_steps
  bool success = false;
  double ret = 0.0;                    ///< undiscounted team return
  double discounted_ret = 0.0;         ///< sum_t gamma^t r_t
  double prefix_discounted_ret = 0.0;  ///< the same over the first prefix_steps steps
  double progress = 0.0;
  // the environment's counters (each environment uses its own subset)
  std::int32_t delivered = 0;
  std::int32_t picked_up = 0;
  std::int32_t collisions = 0;
  std::int32_t found = 0;
  std::int32_t rescued = 0;
  std::int32_t rejected_moves = 0;
  std::int32_t explored_cells = 0;
  double health_rescued = 0.0;
  double coverage = 0.0;
  std::uint32_t dropped_messages = 0;  ///< the simulator's count of dropped messages so far
  bool operator==(const RolloutReport&) const = default;
};

// ---------------------------------------------------------------------------------------------

/// Any message; the machines append the messages they send to an Outbox.
using Message = std::variant<RolloutStart, Observation, Action, RolloutAnnounce, RolloutReturn,
                             DecisionResult, TeamEvent, RolloutReport>;
using Outbox = std::vector<Message>;

enum class Channel : std::uint8_t { kWorld, kTeam, kLogger };

/// The channel a message type travels on.
template <class T>
constexpr Channel ChannelOf() {
  if constexpr (std::is_same_v<T, RolloutAnnounce> || std::is_same_v<T, RolloutReturn> ||
                std::is_same_v<T, DecisionResult> || std::is_same_v<T, TeamEvent>) {
    return Channel::kTeam;
  } else if constexpr (std::is_same_v<T, RolloutReport>) {
    return Channel::kLogger;
  } else {
    return Channel::kWorld;
  }
}

inline Channel ChannelOf(const Message& m) {
  return std::visit([](const auto& x) { return ChannelOf<std::decay_t<decltype(x)>>(); }, m);
}

/// The team channel carries fixed-size scalar messages only: no arrays, sequences, strings or
/// pointers, so no observation, parameter vector or gradient can travel on it.
static_assert(IsScalarMessage<RolloutAnnounce>());
static_assert(IsScalarMessage<RolloutReturn>());
static_assert(IsScalarMessage<DecisionResult>());
static_assert(IsScalarMessage<TeamEvent>());
/// The logger channel and the rollout start are scalar too.
static_assert(IsScalarMessage<RolloutReport>());
static_assert(IsScalarMessage<RolloutStart>());
/// Every message is a plain fixed-size struct (memcpy-able onto the wire).
static_assert(std::is_trivially_copyable_v<Observation> && std::is_standard_layout_v<Observation>);
static_assert(std::is_trivially_copyable_v<Action> && std::is_standard_layout_v<Action>);
static_assert(!IsScalarMessage<Observation>());  // its bounded array stays on the world channel

}  // namespace dcada::protocol
