#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/protocol/messages.h"

namespace dcada::coord {

/// One rollout as the coordinator scheduled it, with the simulator's report.
struct RolloutRecord {
  std::uint32_t rollout_id = 0;
  protocol::Purpose purpose = protocol::Purpose::kNominal;
  std::int64_t episode = -1;   ///< nominal episode index (nominal rollouts), else -1
  std::int64_t decision = -1;  ///< index into RunLog::decisions (evaluation rollouts), else -1
  std::uint32_t round = 0;     ///< adaptation round (evaluation rollouts)
  std::int32_t robot = protocol::kNone;
  std::int32_t candidate = protocol::kNone;
  std::uint32_t repeat = 0;
  std::uint64_t seed = 0;
  std::int32_t max_steps = 0;
  bool truncated = false;  ///< cut by the remaining budget before the episode ended
  bool return_broadcast = false;
  protocol::RolloutReport report;
};

/// One DC-Ada decision (robot `robot` in `round`).
struct DecisionRecord {
  std::uint32_t round = 0;
  std::int32_t robot = 0;
  double baseline_return = 0.0;  ///< R0, mean over the S baseline rollouts
  std::int32_t best_candidate = protocol::kNone;
  double best_return = 0.0;  ///< R_m*, mean over its S rollouts
  std::int32_t accepted = protocol::kNone;
  bool complete = false;  ///< false when the budget ran out during the decision
};

/// A checkpoint: the run's state right after its marker (docs/FAULTS.md §Checkpoints).
struct CheckpointRecord {
  std::uint32_t index = 0;       ///< 1-based
  std::uint32_t seq = 0;         ///< the marker's team seq
  std::uint64_t rollouts = 0;    ///< rollouts logged before it
  std::uint64_t decisions = 0;   ///< decisions begun before it
  std::uint64_t steps_used = 0;  ///< budget used before it
  std::uint64_t nominal_episodes = 0;
};

/// Everything the coordinator logged during a run (it is the central logger).
struct RunLog {
  std::vector<RolloutRecord> rollouts;
  std::vector<DecisionRecord> decisions;
  std::uint64_t steps_used = 0;
  std::uint64_t steps_nominal = 0;
  std::uint64_t steps_evaluation = 0;  ///< DC-Ada baseline and candidate rollouts
  std::uint64_t steps_gradient = 0;    ///< local fine-tuning rollouts
  std::uint64_t nominal_episodes = 0;  ///< all nominal episodes run, truncated ones included
  std::uint64_t truncated_episodes = 0;
  std::uint64_t rounds = 0;
  std::uint64_t perturbations = 0;            ///< random-perturbation events
  std::uint64_t returns_broadcast = 0;        ///< scalar returns sent on the team channel
  std::uint64_t team_messages = 0;            ///< the method's team messages (checkpoints apart)
  std::vector<CheckpointRecord> checkpoints;  ///< markers sent (team messages, not the method's)
  std::array<std::uint64_t, protocol::kNumRobots> accepted_updates{};
};

}  // namespace dcada::coord
