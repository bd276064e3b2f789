#pragma once
// The result files of a run (summary.json, episodes.jsonl, metadata.json), one home for both
// runtimes: the in-process run (common/runtime) and the coordinator's DDS node.

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/config/experiment.h"
#include "common/protocol/messages.h"
#include "common/sim/params.h"
#include "coordinator/coordinator.h"
#include "coordinator/run_log.h"

namespace dcada::results {

/// The version of what a run computes from its config and policy. A change to the code that
/// alters results on purpose (the same change regenerates tests/fingerprint) increments it, so
/// that every sweep re-runs its runs; other changes keep it, so that a rebuilt binary resumes a
/// sweep without redoing it (docs/SWEEPS.md §Resume, interruption, shards).
inline constexpr int kResultsVersion = 2;

/// Provenance recorded in metadata.json.
struct RunInfo {
  std::string command_line;
  std::string policy_source;  ///< e.g. "checkpoint /path/mapping.pb" or "random-init(seed=0)"
  std::string policy_sha256;  ///< the checkpoint's content hash; empty without a checkpoint
};

/// The numbers of summary.json (see docs/METHODS.md for each field).
struct RunSummary {
  std::string env, level, method, ablation, stress;
  std::string world = "default";  ///< the world preset (docs/SIMULATOR.md §World presets)
  std::uint64_t seed = 0;
  std::uint64_t budget = 0;
  std::uint64_t steps_used = 0;
  std::uint64_t steps_nominal = 0;
  std::uint64_t steps_evaluation = 0;
  std::uint64_t steps_gradient = 0;
  std::uint64_t episodes = 0;          ///< counted nominal episodes (not truncated)
  std::uint64_t nominal_episodes = 0;  ///< all nominal episodes run
  std::uint64_t truncated_episodes = 0;
  /// over the counted nominal episodes; empty when there is none
  std::optional<double> mean_reward, std_reward, success_rate, mean_progress, std_progress;
  std::uint64_t rollouts = 0;               ///< every rollout the run executed, of every purpose
  std::uint64_t scalar_feedback_bytes = 0;  ///< 8 bytes per return sent on the team channel
  /// the published convention: 8 bytes per rollout return, for every rollout and every method
  /// (the shared policy included), 8 x rollouts
  std::uint64_t published_feedback_bytes = 0;
  std::array<std::uint64_t, 4> accepted_updates{};
  std::uint64_t decisions = 0;  ///< completed DC-Ada decisions (rounds x robots)
  std::uint64_t rounds = 0;
  std::uint64_t perturbations = 0;
  std::array<std::uint64_t, 4> gradient_updates{};  ///< Adam steps per robot
  int eval_seeds = 0;
  int short_rollout_steps = 0;
  std::uint64_t team_messages = 0;
  std::uint64_t checkpoints = 0;  ///< checkpoint markers (team samples, not the method's)
  std::uint64_t dropped_simulator = 0, dropped_robots = 0, dropped_coordinator = 0;
  /// missing actions the simulator replaced by its fallback (a best-effort world channel with an
  /// action timeout; 0 means every step ran with the robots' own actions)
  std::uint64_t fallback_actions = 0;
  /// the DDS QoS events per topic over every process (a distributed run; none in one process)
  std::map<std::string, config::QosEvents> qos_events;
  std::string task_metric;                 ///< delivered, rescued or coverage
  std::vector<double> task_metric_values;  ///< per counted nominal episode
  std::string policy_source;
  std::string config_hash;  ///< ConfigHash of the run's experiment and policy
  double wall_seconds = 0.0;
  double steps_per_second = 0.0;
};

/// What the simulator and the robots counted, for summary.json: read from the machines in one
/// process, or from the final ProcessStatus of each process over DDS.
struct PeerCounters {
  std::uint64_t dropped_simulator = 0;
  std::uint64_t fallback_actions = 0;               ///< the simulator's (robot x world) fallbacks
  std::uint64_t dropped_robots = 0;                 ///< summed over the robots
  std::array<std::uint64_t, 4> gradient_updates{};  ///< per robot
  /// per topic, summed over the processes (DDS only; none in one process)
  std::map<std::string, config::QosEvents> qos_events;
};

/// The environment's named counters of a report, with the names and in the order of
/// sim::World::Counters for that environment (episodes.jsonl, logs).
std::vector<std::pair<std::string, double>> NamedCounters(sim::EnvKind kind,
                                                          const protocol::RolloutReport& report);

/// The name of the threshold-sensitivity metric of an environment: delivered (warehouse),
/// rescued (search_rescue) or coverage (mapping).
std::string TaskMetricName(sim::EnvKind kind);

/// The canonical text a run's config hash covers, one item a line: a header, kResultsVersion,
/// the policy ("sha256:<content hash>" of a checkpoint, which does not depend on its path, else
/// info.policy_source, e.g. "random-init(seed=0)", which the code and the seed determine) and
/// the whole resolved experiment as config::ExperimentToText prints it.
std::string ConfigHashText(const config::Experiment& experiment, const RunInfo& info);

/// SHA-256 of ConfigHashText as 64 lowercase hex digits: `config_hash` of summary.json and
/// metadata.json; a sweep counts a run as finished only when it matches (docs/SWEEPS.md).
std::string ConfigHash(const config::Experiment& experiment, const RunInfo& info);

/// The run's aggregates from the coordinator's log (no timing fields).
RunSummary Summarize(const config::Experiment& experiment, const coord::RunLog& log);

/// The whole summary of a finished run: Summarize over the coordinator's log, then what the
/// coordinator, the peers, the clock and the run's provenance (policy source, config hash)
/// add. Both runtimes build summary.json with this.
RunSummary FinishSummary(const config::Experiment& experiment,
                         const coord::Coordinator& coordinator, const PeerCounters& peers,
                         double wall_seconds, const RunInfo& info);

/// summary.json: one JSON object (pretty-printed, fixed key order, stable schema).
std::string SummaryJson(const RunSummary& summary);

/// episodes.jsonl: one line per rollout in the order they ran (nominal episodes, evaluation
/// and gradient rollouts, each with a `purpose`) and one `decision` line after each decision's
/// last rollout. Deterministic: no wall-clock field.
std::string EpisodesJsonl(sim::EnvKind kind, const coord::RunLog& log);

/// One line of episodes.jsonl (with its newline): rollout k of the log, or decision `index`.
std::string RolloutLineText(sim::EnvKind kind, const coord::RolloutRecord& record);
std::string DecisionLineText(std::size_t index, const coord::DecisionRecord& decision);

/// metadata.json: time, host, platform, compiler, library versions, git revision, the command
/// line, the policy source, the config hash and the full resolved config.
std::string MetadataJson(const config::Experiment& experiment, const RunInfo& info);

/// Before a run: creates dir, removes a stale summary.json (its presence marks a finished
/// run) and writes metadata.json atomically.
void StartRunFiles(const std::filesystem::path& dir, const config::Experiment& experiment,
                   const RunInfo& info);

/// After a run: episodes.jsonl, then summary.json (last), each written atomically.
void WriteRunFiles(const std::filesystem::path& dir, const config::Experiment& experiment,
                   const coord::RunLog& log, const RunSummary& summary);

}  // namespace dcada::results
