#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>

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
  /// Polled after each finished rollout: true abandons the run (RunInterrupted is thrown; a
  /// journaled run can then be resumed).
  std::function<bool()> stop_requested;
};

/// Thrown when RunCallbacks::stop_requested stopped a run.
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The run journal in the result directory (common/results/journal.h, docs/FAULTS.md).
struct JournalOptions {
  bool write = false;   ///< keep DIR/journal and grow DIR/episodes.jsonl as the run goes
  bool resume = false;  ///< continue from DIR/journal (and keep writing it)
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
///
/// With `journal.write` the run also keeps its journal (robot checkpoints, reports) and grows
/// episodes.jsonl as it goes; with `journal.resume` it continues from the newest checkpoint of
/// out_dir's journal (metadata.json is kept), and its files end identical to those of an
/// undisturbed run.
RunSummary RunExperiment(const config::Experiment& experiment, const nn::Policy& policy,
                         const std::filesystem::path& out_dir, const RunCallbacks& callbacks = {},
                         const RunInfo& info = {}, const JournalOptions& journal = {});

}  // namespace dcada::runtime
