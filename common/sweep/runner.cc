#include "common/sweep/runner.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <thread>

#include "common/results/results.h"
#include "common/sim/params.h"
#include "common/sweep/run_record.h"

namespace dcada::sweep {
namespace {

// thrown from a run's progress callback to abandon it
struct Interrupted {};

// what the workers share; every member is guarded by mutex
class SharedState {
 public:
  SharedState(const std::vector<const SweepJob*>& pending, SweepStatus initial, int slots)
      : pending_(pending), status_(initial), in_flight_(static_cast<std::size_t>(slots), 0) {}

  std::mutex& mutex() { return mutex_; }

  // the next job to run, or null when none is left; call with the mutex held
  const SweepJob* Next() {
    if (next_ >= pending_.size()) return nullptr;
    ++status_.running;
    return pending_[next_++];
  }
  void SetSteps(int slot, std::uint64_t steps) { in_flight_[Slot(slot)] = steps; }
  void Finish(int slot, const SweepJob& job, std::uint64_t steps) {
    --status_.running;
    ++status_.finished;
    finished_steps_ += steps;
    remaining_budget_ -= job.experiment.budget;
    in_flight_[Slot(slot)] = 0;
  }
  void Abandon(int slot) {
    --status_.running;
    in_flight_[Slot(slot)] = 0;
  }
  void SetBudget(std::uint64_t budget) { remaining_budget_ = budget; }
  SweepStatus Snapshot(double elapsed) const {
    SweepStatus s = status_;
    const std::uint64_t running =
        std::accumulate(in_flight_.begin(), in_flight_.end(), std::uint64_t{0});
    s.steps_done = finished_steps_ + running;
    s.steps_remaining = remaining_budget_ - running;
    s.elapsed_seconds = elapsed;
    return s;
  }

 private:
  static std::size_t Slot(int slot) { return static_cast<std::size_t>(slot); }

  std::mutex mutex_;
  const std::vector<const SweepJob*>& pending_;
  std::size_t next_ = 0;
  SweepStatus status_;
  std::vector<std::uint64_t> in_flight_;  // steps of the run in each worker slot
  std::uint64_t finished_steps_ = 0;
  std::uint64_t remaining_budget_ = 0;
};

}  // namespace

std::string JobConfigHash(const SweepJob& job) {
  const results::RunInfo info{"", job.policy_source, job.policy_sha256};
  return results::ConfigHash(job.experiment, info);
}

ResumeCheck CheckFinished(const std::filesystem::path& dir, const SweepJob& job) {
  ResumeCheck check;
  const std::filesystem::path file = dir / "summary.json";
  if (!std::filesystem::exists(file)) return check;
  const RunRecord r = ReadRunRecord(file);
  const config::Experiment& e = job.experiment;
  const RunSpec expected{std::string(sim::EnvName(e.env.kind)),
                         e.level,
                         std::string(config::MethodName(e.method.kind)),
                         e.method.ablation,
                         e.stress.name,
                         e.seed};
  if (!(r.spec == expected) || r.budget != e.budget) {
    std::string msg = file.string();
    msg.append(": a finished run of ")
        .append(r.spec.Id())
        .append(" with budget ")
        .append(std::to_string(r.budget))
        .append(", but this sweep runs ")
        .append(expected.Id())
        .append(" with budget ")
        .append(std::to_string(e.budget))
        .append(" there; use another --out or remove it");
    throw std::runtime_error(msg);
  }
  // the same run: finished only if with the same config, policy and results version
  check.recorded_hash = r.config_hash;
  check.expected_hash = JobConfigHash(job);
  if (r.config_hash.empty()) {
    check.state = RunState::kNoConfigHash;
  } else {
    check.state = r.config_hash == check.expected_hash ? RunState::kFinished : RunState::kChanged;
  }
  return check;
}

std::string RerunReason(const std::filesystem::path& dir, const ResumeCheck& check) {
  constexpr std::size_t kShown = 12;  // hex digits of each hash in the message
  std::string msg = dir.string();
  if (check.state == RunState::kNoConfigHash) {
    return msg.append(": no config hash (a summary written before runs recorded one), re-running");
  }
  return msg.append(": config changed (hash ")
      .append(check.recorded_hash.substr(0, kShown))
      .append(" -> ")
      .append(check.expected_hash.substr(0, kShown))
      .append("), re-running");
}

ExecuteResult ExecuteSweep(const std::vector<SweepJob>& jobs, const ExecuteOptions& options) {
  if (options.jobs < 1) throw std::invalid_argument("--jobs: must be at least 1");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };

  // finished runs are skipped (after checking that they are this sweep's, of the same config);
  // finished runs of another config are run again
  SweepStatus initial;
  initial.total = jobs.size();
  std::vector<const SweepJob*> pending;
  std::uint64_t budget = 0;
  for (const SweepJob& job : jobs) {
    if (job.policy == nullptr) throw std::invalid_argument("sweep: a job without a policy");
    const std::filesystem::path dir = options.out_dir / job.spec.RelativeDir();
    const ResumeCheck check = CheckFinished(dir, job);
    if (check.state == RunState::kFinished) {
      ++initial.skipped;
      continue;
    }
    if (check.state != RunState::kNotFinished) {
      ++initial.rerun;
      if (options.on_rerun) options.on_rerun(job, RerunReason(dir, check));
    }
    pending.push_back(&job);
    budget += job.experiment.budget;
  }

  const int slots = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(options.jobs), pending.size()));
  SharedState state(pending, initial, std::max(slots, 1));
  state.SetBudget(budget);
  std::atomic<bool> halt{false};  // a stop was requested or a run failed
  std::exception_ptr error;
  std::size_t interrupted = 0;
  const auto should_stop = [&] {
    if (!halt.load() && options.stop_requested && options.stop_requested()) halt.store(true);
    return halt.load();
  };

  const auto worker = [&](int slot) {
    for (;;) {
      const SweepJob* job = nullptr;
      {
        const std::lock_guard<std::mutex> lock(state.mutex());
        if (should_stop()) return;
        job = state.Next();
      }
      if (job == nullptr) return;
      const std::filesystem::path dir = options.out_dir / job->spec.RelativeDir();
      runtime::RunCallbacks callbacks;
      callbacks.on_progress = [&](const runtime::RunProgress& p) {
        {
          const std::lock_guard<std::mutex> lock(state.mutex());
          state.SetSteps(slot, p.steps_used);
        }
        if (should_stop()) throw Interrupted{};
      };
      const runtime::RunInfo info{options.command_line, job->policy_source, job->policy_sha256};
      std::optional<runtime::RunSummary> summary;
      try {
        // a partial directory from an interrupted attempt starts afresh
        std::filesystem::remove_all(dir);
        summary = runtime::RunExperiment(job->experiment, *job->policy, dir, callbacks, info);
      } catch (const Interrupted&) {
        const std::lock_guard<std::mutex> lock(state.mutex());
        state.Abandon(slot);
        ++interrupted;
        return;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(state.mutex());
        state.Abandon(slot);
        if (!error) error = std::current_exception();
        halt.store(true);
        return;
      }
      const std::lock_guard<std::mutex> lock(state.mutex());
      state.Finish(slot, *job, summary->steps_used);
      if (!options.on_run_finished) continue;
      try {
        options.on_run_finished(*job, *summary, state.Snapshot(elapsed()));
      } catch (...) {
        if (!error) error = std::current_exception();
        halt.store(true);
        return;
      }
    }
  };

  // one run at a time runs in this thread; more get a thread each
  if (slots <= 1) {
    worker(0);
  } else {
    std::vector<std::thread> threads;
    threads.reserve(static_cast<std::size_t>(slots));
    for (int s = 0; s < slots; ++s) threads.emplace_back(worker, s);
    for (std::thread& t : threads) t.join();
  }
  if (error) std::rethrow_exception(error);

  ExecuteResult result;
  result.wall_seconds = elapsed();
  {
    const std::lock_guard<std::mutex> lock(state.mutex());
    result.status = state.Snapshot(result.wall_seconds);
  }
  result.interrupted = interrupted;
  result.stopped = result.status.done() < result.status.total;
  return result;
}

}  // namespace dcada::sweep
