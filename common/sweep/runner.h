#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "common/config/experiment.h"
#include "common/nn/policy.h"
#include "common/runtime/run_experiment.h"
#include "common/sweep/plan.h"
#include "common/sweep/progress.h"

namespace dcada::sweep {

/// One run of a sweep with everything it needs.
struct SweepJob {
  RunSpec spec;
  config::Experiment experiment;
  const nn::Policy* policy = nullptr;  ///< shared read-only by all runs (each robot copies it)
  std::string policy_source;           ///< recorded in summary.json and metadata.json
};

struct ExecuteOptions {
  std::filesystem::path out_dir;  ///< runs go to out_dir / spec.RelativeDir()
  int jobs = 1;                   ///< runs at a time, each in its own thread
  std::string command_line;       ///< recorded in every run's metadata.json
  /// Polled before each run and after every rollout, from several threads (so it must be
  /// thread-safe, e.g. an atomic load). Once it returns true no run starts and the runs in
  /// progress are abandoned; their directories stay partial and are redone on resume.
  std::function<bool()> stop_requested;
  /// Called after each finished run, one call at a time, from the thread that ran it.
  std::function<void(const SweepJob&, const runtime::RunSummary&, const SweepStatus&)>
      on_run_finished;
};

struct ExecuteResult {
  SweepStatus status;           ///< at the end (running = 0)
  std::size_t interrupted = 0;  ///< runs abandoned by a stop
  bool stopped = false;         ///< stop_requested returned true before the sweep finished
  double wall_seconds = 0.0;
};

/// Whether the run of job in dir has finished, i.e. dir/summary.json exists. Throws
/// std::runtime_error when that summary is of another run (names, seed or budget differ), so
/// that a sweep never counts results of another plan or budget as its own.
bool IsFinished(const std::filesystem::path& dir, const SweepJob& job);

/// Runs the jobs that have not finished, `jobs` at a time. A job's directory is cleared before
/// it runs; RunExperiment writes summary.json last, atomically. Results do not depend on
/// `jobs`: every run is deterministic and shares nothing mutable with the others. The first
/// error of a run stops the sweep (as stop_requested) and is rethrown once the threads have
/// joined.
ExecuteResult ExecuteSweep(const std::vector<SweepJob>& jobs, const ExecuteOptions& options);

}  // namespace dcada::sweep
