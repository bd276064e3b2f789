#include "common/runtime/run_experiment.h"

#include <chrono>

#include "common/runtime/in_process_run.h"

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

  results::PeerCounters peers;
  peers.dropped_simulator = run.sim().stats().dropped();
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

RunSummary RunExperiment(const config::Experiment& experiment, const nn::Policy& policy,
                         const std::filesystem::path& out_dir, const RunCallbacks& callbacks,
                         const RunInfo& info) {
  results::StartRunFiles(out_dir, experiment, info);
  const RunResult result = RunInProcess(experiment, policy, callbacks, info);
  results::WriteRunFiles(out_dir, experiment, result.log, result.summary);
  return result.summary;
}

}  // namespace dcada::runtime
