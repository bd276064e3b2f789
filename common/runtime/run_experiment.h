#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>

#include "common/config/experiment.h"
#include "common/nn/policy.h"
#include "common/results/results.h"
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

/// The result types and files (common/results) under the names the runtime's callers use.
using results::RunInfo;
using results::RunSummary;
using results::SummaryJson;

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
