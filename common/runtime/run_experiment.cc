#include "common/runtime/run_experiment.h"

#include <chrono>

#include "common/core/atomic_file.h"
#include "common/runtime/in_process_run.h"
#include "common/runtime/results.h"

namespace dcada::runtime {

RunResult RunInProcess(const config::Experiment& experiment, const nn::Policy& policy,
                       const RunCallbacks& callbacks, const RunInfo& info) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  InProcessRun run(experiment, policy);

  // deliver every message; report progress after each finished rollout
  InMemoryBus& bus = run.bus();
  const coord::RunLog& log = run.coordinator().log();
  bus.Start();
  std::size_t reported = 0;
  while (bus.DeliverOne()) {
    if (log.rollouts.size() == reported) continue;
    reported = log.rollouts.size();
    if (callbacks.on_progress) {
      callbacks.on_progress(
          {log.steps_used, experiment.budget, log.nominal_episodes, reported, elapsed()});
    }
  }
  run.CheckFinished();
  const double seconds = elapsed();

  RunResult result;
  result.log = log;
  result.bus = bus.stats();
  result.summary = Summarize(experiment, log);
  RunSummary& s = result.summary;
  s.short_rollout_steps = run.coordinator().short_rollout_steps();
  s.policy_source = info.policy_source;
  s.dropped_simulator = run.sim().stats().dropped();
  s.dropped_coordinator = run.coordinator().stats().dropped();
  for (int i = 0; i < protocol::kNumRobots; ++i) {
    const auto u = static_cast<std::size_t>(i);
    s.dropped_robots += run.robot(i).stats().dropped();
    s.gradient_updates[u] = run.robot(i).stats().gradient_updates;
    result.final_phi[u] = run.robot(i).phi();
  }
  s.wall_seconds = seconds;
  s.steps_per_second = seconds > 0.0 ? static_cast<double>(log.steps_used) / seconds : 0.0;
  return result;
}

RunSummary RunExperiment(const config::Experiment& experiment, const nn::Policy& policy,
                         const std::filesystem::path& out_dir, const RunCallbacks& callbacks,
                         const RunInfo& info) {
  // a stale summary would mark an unfinished run as finished
  std::filesystem::create_directories(out_dir);
  std::filesystem::remove(out_dir / "summary.json");
  core::WriteFileAtomic(out_dir / "metadata.json", MetadataJson(experiment, info));
  const RunResult result = RunInProcess(experiment, policy, callbacks, info);
  core::WriteFileAtomic(out_dir / "episodes.jsonl", EpisodesJsonl(experiment.env.kind, result.log));
  core::WriteFileAtomic(out_dir / "summary.json", SummaryJson(result.summary));
  return result.summary;
}

}  // namespace dcada::runtime
