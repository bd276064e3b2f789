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
  std::string policy_sha256;           ///< the checkpoint's content hash; empty without one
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
  /// Called before any run starts for each finished run that is run again, with RerunReason.
  std::function<void(const SweepJob&, const std::string& reason)> on_rerun;
};

struct ExecuteResult {
  SweepStatus status;           ///< at the end (running = 0)
  std::size_t interrupted = 0;  ///< runs abandoned by a stop
  bool stopped = false;         ///< stop_requested returned true before the sweep finished
  double wall_seconds = 0.0;
};

/// The config hash the run of a job records (results::ConfigHash of its experiment and policy).
std::string JobConfigHash(const SweepJob& job);

/// What a run's directory holds when a sweep resumes.
enum class RunState {
  kNotFinished,   ///< no summary.json
  kFinished,      ///< a summary.json with the job's config hash: skipped
  kChanged,       ///< a summary.json with another config hash: run again
  kNoConfigHash,  ///< a summary.json written before runs recorded a config hash: run again
};

struct ResumeCheck {
  RunState state = RunState::kNotFinished;
  std::string recorded_hash;  ///< of summary.json (empty when none)
  std::string expected_hash;  ///< JobConfigHash of the job
};

/// Whether the run of job in dir has finished with the job's config: dir/summary.json exists
/// and records JobConfigHash(job). Throws std::runtime_error when that summary is of another
/// run (names, seed or budget differ), so that a sweep never counts results of another plan or
/// budget as its own.
ResumeCheck CheckFinished(const std::filesystem::path& dir, const SweepJob& job);

/// Why a finished run is run again (check.state kChanged or kNoConfigHash), e.g.
/// "<dir>: config changed (hash 1a2b3c4d5e6f -> 9f8e7d6c5b4a), re-running".
std::string RerunReason(const std::filesystem::path& dir, const ResumeCheck& check);

/// Runs the jobs that have not finished (CheckFinished: a run finished with another config hash,
/// or none, runs again and counts in SweepStatus::rerun), `jobs` at a time. A job's directory is
/// cleared before it runs; RunExperiment writes summary.json last, atomically. Results do not
/// depend on `jobs`: every run is deterministic and shares nothing mutable with the others. The
/// first error of a run stops the sweep (as stop_requested) and is rethrown once the threads have
/// joined.
ExecuteResult ExecuteSweep(const std::vector<SweepJob>& jobs, const ExecuteOptions& options);

}  // namespace dcada::sweep
