#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "common/config/experiment.h"
#include "common/config/method_params.h"
#include "common/protocol/messages.h"
#include "coordinator/run_log.h"

namespace dcada::coord {

/// What the coordinator needs: the run seed, the budget, the horizon and the method.
struct CoordinatorConfig {
  std::uint64_t run_seed = 0;
  std::uint64_t budget = 0;  ///< joint environment steps
  int horizon = 0;           ///< T
  config::MethodParams method;
  /// The most rollouts of one batch (1: one rollout at a time). Methods whose robots change
  /// state within a rollout (obs_norm, local_ft) always run one at a time.
  int max_batch = 1;
  /// A checkpoint (a consistent point, docs/FAULTS.md §Checkpoints) before every nominal episode
  /// whose index is a positive multiple of this (0: none). Results do not depend on it.
  int checkpoint_episodes = 0;

  static CoordinatorConfig From(const config::Experiment& experiment);
};

/// What the coordinator dropped (a report that contradicts what was started throws instead).
struct CoordinatorStats {
  std::uint64_t dropped_unexpected = 0;  ///< a repeated report, or any report after the run
  std::uint64_t dropped() const { return dropped_unexpected; }
};

/// Tc = round(fraction * T), at least 1.
int ShortRolloutSteps(int horizon, double fraction);

/// The coordinator as a message-driven state machine (no I/O, no clock, no threads). It owns
/// the schedule (nominal episodes, adaptation rounds, which robot and candidate each rollout is
/// for, episode seeds), the budget and the accept/reject decision.
///
/// Rollouts run side by side: the coordinator keeps up to max_batch rollouts of the sequential
/// schedule running at once, starting the next one as soon as it needs nothing that is still
/// running (a DC-Ada decision waits for its evaluations only; the transforms a running rollout
/// uses stay as they were when it was announced) and fits the remaining budget at full length
/// with everything in flight (a rollout that does not fit waits until nothing runs, then is
/// cut to the budget), so every rollout runs exactly as it would one at a time. Reports are
/// logged in schedule order, so the log, the budget accounting, the broadcast returns and the
/// decisions are those of the sequential schedule whatever max_batch and the timing. It receives
/// nothing but RolloutReports (scalars): every other message type is rejected at compile time, so
/// it can never see an observation, an action, a parameter vector or a gradient. It sends team
/// messages (announcements, scalar returns, decisions, events) and RolloutStarts.
class Coordinator {
 public:
  /// Throws std::invalid_argument for an unknown method or unusable hyperparameters.
  explicit Coordinator(const CoordinatorConfig& config);

  /// Begins the run: RunStart on the team channel, then the first rollout (or RunEnd when the
  /// budget is 0).
  void Start(protocol::Outbox* out);
  /// The simulator's report of a running rollout. A repeat of a report already received, or
  /// any report after the run, is counted and dropped; a report that contradicts what was
  /// started (another seed or step limit, steps out of range, cut but not done), a second
  /// different report for one rollout, or a report for a rollout never started throws
  /// std::runtime_error: it did not come from the run's simulator, and the run must fail.
  void Handle(const protocol::RolloutReport& report, protocol::Outbox* out);
  /// No other message type can be handed to the coordinator.
  template <class T>
  void Handle(const T&, protocol::Outbox*) = delete;

  /// Instead of Start: rebuilds the state the coordinator had right after sending checkpoint
  /// `checkpoint` (1-based), by running the schedule again with `reports`, the reports it
  /// logged, in log order (it sends nothing); returns the messages it sends after that
  /// checkpoint's marker, which a resumed run sends first. Throws std::runtime_error when the
  /// reports end before the checkpoint, or do not fit the schedule (another run's journal).
  protocol::Outbox ResumeAt(std::uint32_t checkpoint,
                            const std::vector<protocol::RolloutReport>& reports);

  /// The budget is spent and RunEnd was sent.
  bool finished() const { return finished_; }
  const RunLog& log() const { return log_; }
  const CoordinatorStats& stats() const { return stats_; }
  /// Tc of this run's evaluation and gradient rollouts.
  int short_rollout_steps() const { return tc_; }

 private:
  enum class Schedule { kNominalOnly, kDcAda, kRandomPerturb, kLocalFt };
  /// What the schedule does next: a nominal episode, an evaluation rollout of the current
  /// decision, a gradient rollout, the decision (once its evaluations are reported) or the
  /// perturbation (sent just before the next rollout starts).
  enum class Next { kNominal, kEvaluation, kGradient, kDecide, kPerturb };

  struct Pending {
    std::uint32_t rollout_id = 0;
    protocol::Purpose purpose = protocol::Purpose::kNominal;
    std::int32_t robot = protocol::kNone;
    std::int32_t candidate = protocol::kNone;
    std::uint32_t round = 0;
    std::uint32_t repeat = 0;
    std::uint64_t seed = 0;
    std::int32_t length = 0;        ///< the rollout's nominal length (T or Tc)
    std::int32_t max_steps = 0;     ///< its length cut to the remaining budget
    std::int32_t prefix_steps = 0;  ///< the report's discounted prefix (0: none)
    std::int64_t decision = -1;     ///< index into RunLog::decisions (evaluations)
    bool reported = false;
    bool return_sent = false;  ///< an evaluation's return, sent before its decision
    protocol::RolloutReport report;
  };

  void Plan(protocol::Outbox* out);
  Pending NextRollout() const;
  void Advance();
  void Process(const Pending& p, protocol::Outbox* out);
  /// The current decision's evaluations are all reported: decide unless the run is over.
  void MaybeDecide(protocol::Outbox* out);
  void StartDecision(protocol::Outbox* out);
  void Decide(protocol::Outbox* out);
  /// Sends rollout p's return (the caller marks its record's return_broadcast).
  void Broadcast(const Pending& p, protocol::ReturnKind kind, double value, protocol::Outbox* out);
  void SendEvent(protocol::EventKind kind, std::int32_t robot, std::uint32_t round,
                 std::int32_t count, protocol::Outbox* out);
  void Finish(protocol::Outbox* out);
  /// Whether the schedule's cursor is at a checkpoint that has not been sent.
  bool CheckpointDue() const;
  void SendCheckpoint(protocol::Outbox* out);
  std::uint64_t EvaluationSeed(std::int32_t candidate, std::uint32_t repeat) const;
  bool Due(std::uint64_t nominal_episodes) const;

  CoordinatorConfig config_;
  Schedule schedule_;
  int tc_;
  int interval_;    // K
  int candidates_;  // M
  int eval_seeds_;  // S
  double gamma_;
  int max_batch_;
  bool started_ = false;
  bool finished_ = false;
  // the rollouts started and not yet logged, in schedule order (front: the next to log)
  std::deque<Pending> started_rollouts_;
  int running_ = 0;                   // started, not yet reported
  std::uint64_t unlogged_steps_ = 0;  // max_steps of every rollout started and not yet logged
  std::uint32_t next_batch_id_ = 0;
  std::uint32_t next_rollout_id_ = 0;
  std::uint32_t next_seq_ = 0;
  // the schedule's cursor: what comes after the rollouts already started
  Next next_ = Next::kNominal;
  std::uint64_t planned_nominal_ = 0;  // nominal episodes started
  // the current DC-Ada decision
  bool decision_started_ = false;
  std::uint32_t round_ = 0;
  std::int32_t decision_robot_ = 0;
  int eval_slot_ = 0;                  // (candidate + 1) * S + repeat of the next evaluation
  int eval_reported_ = 0;              // the current decision's evaluations reported
  std::vector<double> eval_returns_;   // per slot, summed in slot order by Decide
  std::uint64_t checkpointed_at_ = 0;  // planned_nominal_ of the newest checkpoint
  RunLog log_;
  CoordinatorStats stats_;
};

}  // namespace dcada::coord
