#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/config/experiment.h"
#include "common/nn/policy.h"
#include "common/runtime/in_memory_bus.h"
#include "coordinator/run_log.h"

namespace dcada::runtime {

/// Where a run stands; passed to RunCallbacks::on_progress after every rollout.
struct RunProgress {
  std::uint64_t steps_used = 0;
  std::uint64_t budget = 0;
  std::uint64_t nominal_episodes = 0;
  std::uint64_t rollouts = 0;
  double wall_seconds = 0.0;
};

struct RunCallbacks {
  /// Called from the running thread after each finished rollout (e.g. for an ETA).
  std::function<void(const RunProgress&)> on_progress;
};

/// Provenance recorded in metadata.json.
struct RunInfo {
  std::string command_line;
  std::string policy_source;  ///< e.g. "checkpoint /path/mapping.pb" or "random-init(seed=0)"
};

/// The numbers of summary.json (see docs/METHODS.md for each field).
struct RunSummary {
  std::string env, level, method, ablation, stress;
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
  std::uint64_t rollouts = 0;
  std::uint64_t scalar_feedback_bytes = 0;  ///< 8 bytes per return sent on the team channel
  std::array<std::uint64_t, 4> accepted_updates{};
  std::uint64_t decisions = 0;  ///< completed DC-Ada decisions (rounds x robots)
  std::uint64_t rounds = 0;
  std::uint64_t perturbations = 0;
  std::array<std::uint64_t, 4> gradient_updates{};  ///< Adam steps per robot
  int eval_seeds = 0;
  int short_rollout_steps = 0;
  std::uint64_t team_messages = 0;
  std::uint64_t dropped_simulator = 0, dropped_robots = 0, dropped_coordinator = 0;
  std::string task_metric;                 ///< delivered, rescued or coverage
  std::vector<double> task_metric_values;  ///< per counted nominal episode
  std::string policy_source;
  double wall_seconds = 0.0;
  double steps_per_second = 0.0;
};

/// Everything an in-process run produced.
struct RunResult {
  RunSummary summary;
  coord::RunLog log;
  BusStats bus;
  std::array<Eigen::VectorXf, 4> final_phi;  ///< each robot's transform at the end
};

/// Runs one experiment in this process (one simulator, four robots, one coordinator over the
/// in-memory bus) and returns its results; writes nothing. Thread-safe: concurrent calls on
/// different experiments share nothing (every robot copies the policy).
RunResult RunInProcess(const config::Experiment& experiment, const nn::Policy& policy,
                       const RunCallbacks& callbacks = {}, const RunInfo& info = {});

/// RunInProcess, then the result files in out_dir (created): metadata.json, episodes.jsonl and
/// summary.json, each written atomically, summary.json last (its presence marks a finished
/// run; a stale one is removed first). Thread-safe as RunInProcess.
RunSummary RunExperiment(const config::Experiment& experiment, const nn::Policy& policy,
                         const std::filesystem::path& out_dir, const RunCallbacks& callbacks = {},
                         const RunInfo& info = {});

}  // namespace dcada::runtime
