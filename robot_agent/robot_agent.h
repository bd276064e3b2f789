#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "common/config/method_params.h"
#include "common/core/rng.h"
#include "common/nn/policy.h"
#include "common/nn/transform.h"
#include "common/protocol/messages.h"
#include "robot_agent/local_fine_tuner.h"
#include "robot_agent/obs_normalizer.h"

namespace dcada::robot {

/// What one robot agent needs to know: its index, the run seed and the method.
struct RobotConfig {
  int robot = 0;
  std::uint64_t run_seed = 0;
  config::MethodParams method;
};

/// What a robot agent counted; every dropped message is counted under one reason.
struct RobotStats {
  std::uint64_t actions_sent = 0;            ///< one per world and step
  std::uint64_t observations_deferred = 0;   ///< arrived before a rollout's announcement
  std::uint64_t team_reordered = 0;          ///< team messages held until their turn (seq)
  std::uint64_t steps_skipped = 0;           ///< steps whose observation never came (lost)
  std::uint64_t dropped_wrong_robot = 0;     ///< an observation addressed to another robot
  std::uint64_t dropped_stale = 0;           ///< for an earlier rollout, or an earlier step
  std::uint64_t dropped_duplicate_team = 0;  ///< a team message whose seq was already applied
  std::uint64_t dropped_malformed = 0;       ///< wrong dimension, candidate or event out of range
  std::uint64_t dropped_idle = 0;            ///< anything but a RunStart outside a run
  std::uint64_t accepted_updates = 0;
  std::uint64_t perturbations = 0;
  std::uint64_t gradient_updates = 0;  ///< Adam steps applied
  std::uint64_t checkpoints = 0;       ///< checkpoint markers applied
  /// the observation of the step answered last came again (resent by the simulator after a
  /// loss): the same action went again, computed once (not dropped)
  std::uint64_t actions_resent = 0;
  std::uint64_t dropped() const;
};

/// A robot's state at a checkpoint (docs/FAULTS.md §Checkpoints): a binary record of its
/// transform, statistics, optimiser, random streams, team position and counters.
struct RobotCheckpoint {
  std::uint32_t index = 0;  ///< the checkpoint (1-based)
  std::string state;
};

/// One robot as a message-driven state machine (no I/O, no clock, no threads). It owns its copy
/// of the frozen policy, its transform phi_i, its perturbation stream Rng(run_seed, kPerturb, i),
/// the candidate perturbations of its current decision, its observation statistics and its
/// fine-tuning state. It maps its own observation to its action, a_i = pi(g_phi_i(o_i)), and
/// reacts to team messages; it never sees another robot's observation.
///
/// Team messages are applied in `seq` order (early ones wait, repeated ones are dropped). Each
/// announcement binds its rollout to the transform it runs with (phi_i, or phi_i + sigma * eps_m
/// for the deciding robot's candidate m); an observation carries one row per live world of a
/// batch, each answered with that rollout's transform. An observation with a row whose rollout
/// is not yet announced waits for the announcement.
class RobotAgent {
 public:
  /// Copies the policy. Methods: dcada, random_perturb and local_ft put the transform in front
  /// of the policy; shared and obs_norm do not; normalize_obs normalises first.
  RobotAgent(const RobotConfig& config, const nn::Policy& policy);

  /// Answers with an Action; throws std::runtime_error naming the robot, the rollout and the
  /// step when the policy gives a NaN or infinite action (the run must fail).
  void Handle(const protocol::Observation& obs, protocol::Outbox* out);
  void Handle(const protocol::RolloutAnnounce& msg, protocol::Outbox* out);
  void Handle(const protocol::RolloutReturn& msg, protocol::Outbox* out);
  /// Checks every decision (any robot's) against the returns broadcast for its evaluations
  /// with the decision rule (protocol/decision_rule.h): one that contradicts them, or comes
  /// without them, throws std::runtime_error (the run must fail). The deciding robot then
  /// applies it.
  void Handle(const protocol::DecisionResult& msg, protocol::Outbox* out);
  void Handle(const protocol::TeamEvent& msg, protocol::Outbox* out);

  /// The state recorded when the newest checkpoint marker was applied, once (the transport edge
  /// makes it durable before it sends anything else, so no later work runs without it).
  std::optional<RobotCheckpoint> TakeCheckpoint();
  /// Continues a run from a state recorded at a checkpoint (instead of its RunStart): the team
  /// messages after the marker follow; the world's steps are numbered from 0 again (a new
  /// simulator). Throws std::runtime_error naming `what` when the record is damaged or of
  /// another robot, run seed, method or transform size.
  void Restore(std::string_view state, const std::string& what);

  int robot() const { return config_.robot; }
  /// The transform's current parameters phi_i.
  const Eigen::VectorXf& phi() const { return transform_.params(); }
  /// The perturbation eps_m of the current decision's candidate m (empty outside a decision).
  Eigen::VectorXf candidate_noise(int m) const;
  const ObsNormalizer& normalizer() const { return normalizer_; }
  /// Whether a run is in progress (between RunStart and RunEnd).
  bool in_run() const { return in_run_; }
  const RobotStats& stats() const { return stats_; }

 private:
  using TeamMessage = std::variant<protocol::RolloutAnnounce, protocol::RolloutReturn,
                                   protocol::DecisionResult, protocol::TeamEvent>;

  // sequencing of team messages
  void Enqueue(const TeamMessage& msg, std::uint32_t seq, protocol::Outbox* out);
  void Apply(const TeamMessage& msg, protocol::Outbox* out);
  void Apply(const protocol::RolloutAnnounce& msg, protocol::Outbox* out);
  void Apply(const protocol::RolloutReturn& msg, protocol::Outbox* out);
  void Apply(const protocol::DecisionResult& msg, protocol::Outbox* out);
  void Apply(const protocol::TeamEvent& msg, protocol::Outbox* out);

  void ResetRun();
  std::string Snapshot(std::uint32_t index) const;
  /// Acts on `obs`, or keeps it for later when a row's rollout is not yet announced (`retry`:
  /// it is the kept one, tried again).
  void Receive(const protocol::Observation& obs, bool retry, protocol::Outbox* out);
  void Act(const protocol::Observation& obs, protocol::Outbox* out);
  void DrawNoise(Eigen::Ref<Eigen::VectorXf> noise);
  void AddScaled(float scale, const Eigen::Ref<const Eigen::VectorXf>& noise, Eigen::VectorXf* phi);

  RobotConfig config_;
  const nn::Policy policy_;
  bool uses_transform_;
  int candidates_;
  float sigma_;
  float step_;  // alpha * sigma
  nn::Transform transform_;
  std::vector<nn::Transform> candidate_;  // phi + sigma * eps_m for candidate m's rollouts
  ObsNormalizer normalizer_;
  std::unique_ptr<LocalFineTuner> tuner_;
  core::Rng perturb_rng_;
  core::Rng action_rng_;

  // run and team sequencing
  bool in_run_ = false;
  bool ended_ = false;  // a run has ended; only a new RunStart is accepted
  std::uint32_t next_seq_ = 0;
  std::vector<std::pair<std::uint32_t, TeamMessage>> held_;

  // announced rollouts and the transform each runs with
  struct Binding {
    std::uint32_t rollout_id = 0;
    protocol::Purpose purpose = protocol::Purpose::kNominal;
    const nn::Transform* transform = nullptr;
  };
  const Binding* Find(std::uint32_t rollout_id) const;
  std::vector<Binding> bound_;  // in announcement (= rollout id) order, capacity kept
  std::optional<std::uint32_t> newest_announced_;
  // transforms of running rollouts that phi has moved away from (reused once unused)
  std::vector<std::unique_ptr<nn::Transform>> kept_;
  void KeepRunningTransform();
  // the simulator's next step (numbered over the run)
  std::int32_t next_step_ = 0;
  std::optional<protocol::Observation> deferred_;
  // the last action sent, for a resent observation of its step
  protocol::Action last_action_;
  bool has_last_action_ = false;

  // current decision: eps_m in column m
  bool deciding_ = false;
  Eigen::MatrixXf noise_;
  Eigen::VectorXf scratch_noise_;
  Eigen::VectorXf delta_;

  // the decision being checked (any robot's): its evaluations' returns by slot
  // (docs/METHODS.md §Verifiable decisions)
  struct DecisionCheck {
    bool open = false;
    std::uint32_t round = 0;
    std::int32_t robot = protocol::kNone;
    std::vector<double> returns;  // slot (m + 1) * S + s
    std::vector<bool> have;
    std::vector<std::pair<std::uint32_t, std::size_t>> slot_of;  // rollout id -> slot
  };
  void Verify(const protocol::DecisionResult& msg) const;
  DecisionCheck check_;

  // local fine-tuning: the gradient rollout and its baseline
  std::optional<std::uint32_t> gradient_rollout_;
  std::optional<double> crn_baseline_;
  double return_sum_ = 0.0;
  std::int64_t return_count_ = 0;

  std::optional<RobotCheckpoint> checkpoint_;  // recorded, not yet taken

  // per-step scratch
  std::vector<float> input_;   // one row's observation, normalised
  std::vector<float> inputs_;  // the policy's input of every row of a batch, row after row
  RobotStats stats_;
};

}  // namespace dcada::robot
