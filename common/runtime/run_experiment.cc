#include "common/runtime/run_experiment.h"

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "common/core/atomic_file.h"
#include "common/core/journal_paths.h"
#include "common/results/journal.h"

#include "common/runtime/in_process_run.h"

namespace dcada::runtime {

namespace {

RunResult Execute(const config::Experiment& experiment, const nn::Policy& policy,
                  const RunCallbacks& callbacks, const RunInfo& info,
                  const std::filesystem::path* journal_dir, bool resume) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  InProcessRun run(experiment, policy);

  // deliver every message; report progress after each finished rollout
  InMemoryBus& bus = run.bus();
  const coord::RunLog& log = run.coordinator().log();
  std::unique_ptr<results::RunJournalWriter> journal;
  if (journal_dir != nullptr) {
    std::optional<results::ResumePoint> point;
    if (resume) point = results::FindResumePoint(*journal_dir, protocol::kNumRobots);
    if (point && point->at.record.index > 0) {
      const std::uint32_t k = point->at.record.index;
      for (int i = 0; i < protocol::kNumRobots; ++i) {
        const std::filesystem::path file = results::RobotCheckpointFile(*journal_dir, i, k);
        run.robot(i).Restore(core::ReadFileBytes(file), file.string());
      }
      for (const protocol::Message& m : run.coordinator().ResumeAt(k, point->reports)) {
        bus.Post(m);
      }
    } else {
      bus.Start();
    }
    journal = std::make_unique<results::RunJournalWriter>(*journal_dir, experiment.env.kind,
                                                          point ? &*point : nullptr);
  } else {
    bus.Start();
  }
  std::size_t reported = log.rollouts.size();
  while (bus.DeliverOne()) {
    if (journal != nullptr) {
      for (int i = 0; i < protocol::kNumRobots; ++i) {
        if (std::optional<robot::RobotCheckpoint> c = run.robot(i).TakeCheckpoint()) {
          core::WriteRobotCheckpoint(*journal_dir, i, c->index, c->state);
        }
      }
      journal->Update(log);
    }
    if (log.rollouts.size() == reported) continue;
    reported = log.rollouts.size();
    if (callbacks.on_progress) {
      callbacks.on_progress(
          {log.steps_used, experiment.budget, log.nominal_episodes, reported, elapsed()});
    }
    if (callbacks.stop_requested && !run.coordinator().finished() && callbacks.stop_requested()) {
      throw RunInterrupted("the run was stopped after " + std::to_string(log.steps_used) +
                           " steps");
    }
  }
  run.CheckFinished();
  if (journal != nullptr) journal->Finish(log);
  const double seconds = elapsed();

  results::PeerCounters peers;
  peers.dropped_simulator = run.sim().stats().dropped();
  peers.fallback_actions = run.sim().stats().fallback_actions;
  RunResult result;
  for (int i = 0; i < protocol::kNumRobots; ++i) {
    const auto u = static_cast<std::size_t>(i);
    peers.dropped_robots += run.robot(i).stats().dropped();
    peers.gradient_updates[u] = run.robot(i).stats().gradient_updates;
    result.final_phi[u] = run.robot(i).phi();
  }
  result.log = log;
  result.bus = bus.stats();
  result.summary = results::FinishSummary(experiment, run.coordinator(), peers, seconds, info);
  return result;
}

}  // namespace

RunResult RunInProcess(const config::Experiment& experiment, const nn::Policy& policy,
                       const RunCallbacks& callbacks, const RunInfo& info) {
  return Execute(experiment, policy, callbacks, info, nullptr, false);
}

RunSummary RunExperiment(const config::Experiment& experiment, const nn::Policy& policy,
                         const std::filesystem::path& out_dir, const RunCallbacks& callbacks,
                         const RunInfo& info, const JournalOptions& journal) {
  if (journal.resume) {
    std::filesystem::remove(out_dir / "summary.json");
  } else {
    results::StartRunFiles(out_dir, experiment, info);
  }
  const bool journaled = journal.write || journal.resume;
  const RunResult result =
      Execute(experiment, policy, callbacks, info, journaled ? &out_dir : nullptr, journal.resume);
  results::WriteRunFiles(out_dir, experiment, result.log, result.summary);
  return result.summary;
}

}  // namespace dcada::runtime
