#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/core/atomic_file.h"
#include "common/core/build_info.h"
#include "common/launch/stop_signals.h"
#include "common/sweep/plan.h"
#include "common/sweep/report.h"
#include "common/sweep/runner.h"

namespace dcada::cli {
namespace {

using Json = nlohmann::ordered_json;

// one policy per source (checkpoint file, or the initialisation of an environment and seed),
// loaded before the runs start and then shared read-only: every robot copies it
class PolicyCache {
 public:
  const PolicySource& Get(const config::Experiment& exp) {
    const auto file = FindCheckpoint(exp.checkpoint);
    std::string key = file ? "file:" + file->string() : "init:";
    if (!file) key.append(sim::EnvName(exp.env.kind)).append(":").append(std::to_string(exp.seed));
    auto it = cache_.find(key);
    if (it == cache_.end()) {
      it = cache_.emplace(key, ResolvePolicy(exp, PolicyChoice::kCheckpoint, false)).first;
    }
    return it->second;
  }
  std::size_t size() const { return cache_.size(); }

 private:
  std::map<std::string, PolicySource> cache_;
};

std::string Shorten(const std::optional<double>& v, int decimals, double scale = 1.0) {
  return v ? sweep::Fixed(*v * scale, decimals) : std::string("n/a");
}

}  // namespace

int RunSweep(const SweepOptions& opts, std::ostream& out) {
  if (opts.out.empty()) throw std::invalid_argument("--out: a sweep directory is required");
  if (opts.jobs < 1) throw std::invalid_argument("--jobs: must be at least 1");
  // a relative plan is looked up like a checkpoint: working directory, then the source tree
  const auto plan_file = FindCheckpoint(opts.plan);
  if (!plan_file) throw std::invalid_argument("--plan: " + opts.plan + ": no such file");
  const sweep::Plan plan = sweep::LoadPlan(*plan_file);
  const std::vector<sweep::RunSpec> all = sweep::ExpandPlan(plan);
  const sweep::Shard shard = opts.shard.empty() ? sweep::Shard{} : sweep::ParseShard(opts.shard);
  const std::vector<sweep::RunSpec> runs = sweep::SelectShard(all, shard);

  // every run's experiment is resolved (and so validated) before the first one starts
  std::optional<std::uint64_t> budget = opts.budget ? opts.budget : plan.budget;
  const std::optional<std::string> world = opts.world.empty() ? plan.world : opts.world;
  PolicyCache policies;
  std::vector<sweep::SweepJob> jobs;
  for (const sweep::RunSpec& spec : runs) {
    config::Overrides o;
    o.env = spec.env;
    o.level = spec.level;
    o.method = spec.method;
    o.ablation = spec.ablation;
    o.stress = spec.stress;
    o.seed = spec.seed;
    o.budget = budget;
    o.world = world;
    sweep::SweepJob job{spec, config::LoadExperiment(plan.config, o), nullptr, "", ""};
    const PolicySource& source = policies.Get(job.experiment);
    job.policy = source.policy.get();
    job.policy_source = source.description;
    job.policy_sha256 = source.content_sha256;
    jobs.push_back(std::move(job));
  }
  if (!budget && !jobs.empty()) budget = jobs.front().experiment.budget;
  const std::string shard_text =
      opts.shard.empty() ? "" : fmt::format("{}/{}", shard.index, shard.count);
  spdlog::info("sweep: plan '{}' ({}): {} runs{}, {} policies, {} at a time -> {}", plan.name,
               plan.source, all.size(),
               shard_text.empty() ? "" : fmt::format(", shard {} has {}", shard_text, runs.size()),
               policies.size(), opts.jobs, opts.out);

  // Ctrl-C / SIGTERM (or the test hook) stops the sweep between two rollouts
  const launch::StopSignals signals;
  std::atomic<std::size_t> finished_here{0};
  std::atomic<bool> announced{false};
  sweep::ExecuteOptions exec;
  exec.out_dir = opts.out;
  exec.jobs = opts.jobs;
  exec.command_line = opts.command_line;
  exec.stop_requested = [&] {
    const bool hook = opts.stop_after_runs > 0 && finished_here.load() >= opts.stop_after_runs;
    if (launch::StopSignals::Received() == 0 && !hook) return false;
    if (!announced.exchange(true)) {
      spdlog::info(
          "sweep: stopping; runs in progress are abandoned and redone when the same command "
          "runs again");
    }
    return true;
  };
  exec.on_rerun = [](const sweep::SweepJob&, const std::string& reason) {
    spdlog::info("sweep: {}", reason);
  };
  exec.on_run_finished = [&](const sweep::SweepJob& job, const runtime::RunSummary& s,
                             const sweep::SweepStatus& status) {
    ++finished_here;
    const std::string last =
        fmt::format("{} (reward {}, success {}%, {:.1f} s)", job.spec.Id(),
                    Shorten(s.mean_reward, 2), Shorten(s.success_rate, 0, 100.0), s.wall_seconds);
    spdlog::info("sweep: {}", sweep::FormatStatus(status, last));
  };
  const std::string started = core::UtcNow();
  const sweep::ExecuteResult result = sweep::ExecuteSweep(jobs, exec);
  const sweep::SweepStatus& st = result.status;

  // sweep.json: the plan, the command, the revision and the totals, written last
  Json totals;
  totals["runs_in_plan"] = all.size();
  totals["runs"] = st.total;
  totals["skipped"] = st.skipped;
  totals["rerun"] = st.rerun;
  totals["finished"] = st.finished;
  totals["interrupted"] = result.interrupted;
  totals["remaining"] = st.total - st.done();
  totals["steps"] = st.steps_done;
  Json j;
  j["schema"] = "dcada.sweep.v1";
  j["status"] = result.stopped ? "stopped" : "complete";
  j["plan"] = {{"name", plan.name},
               {"description", plan.description},
               {"file", plan_file->string()},
               {"text", plan.text}};
  j["shard"] = shard_text.empty() ? Json(nullptr) : Json(shard_text);
  j["budget"] = budget ? Json(*budget) : Json(nullptr);
  j["world"] = jobs.empty() ? Json(nullptr) : Json(jobs.front().experiment.env.world);
  j["jobs"] = opts.jobs;
  j["command_line"] = opts.command_line;
  j["git_revision"] = core::GitRevision();
  j["started"] = started;
  j["ended"] = core::UtcNow();
  j["totals"] = totals;
  j["wall_seconds"] = result.wall_seconds;
  j["steps_per_second"] = st.StepsPerSecond();
  const std::string name = shard_text.empty()
                               ? std::string("sweep.json")
                               : fmt::format("sweep-shard-{}-of-{}.json", shard.index, shard.count);
  const std::filesystem::path record = std::filesystem::path(opts.out) / name;
  core::WriteFileAtomic(record, j.dump(2).append("\n"));

  spdlog::info("sweep: {} ({} finished now, {} skipped, {} rerun, {} left) in {}; {}",
               j["status"].get<std::string>(), st.finished, st.skipped, st.rerun,
               st.total - st.done(), sweep::FormatDuration(result.wall_seconds), record.string());
  Json line = totals;
  line["status"] = j["status"];
  line["out"] = opts.out;
  out << line.dump() << "\n";
  return result.stopped ? 130 : 0;
}

Subcommand RegisterSweep(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "run the experiments of a plan (configs/sweeps/*.pbtxt) into DIR/runs/...; re-running "
      "resumes, skipping finished runs");
  cmd->add_option("--plan", opts->plan, "sweep plan (protobuf text, dcada.schema.SweepPlan)")
      ->required();
  cmd->add_option("--jobs", opts->jobs,
                  "runs at a time, one thread each (results do not depend on it)")
      ->check(WholeNumberIn(1, 256))
      ->capture_default_str();
  cmd->add_option("--out", opts->out,
                  "sweep directory: runs/<env>/<level>/<method>[-<ablation>]/<stress>/seed<N>/ "
                  "and sweep.json")
      ->required();
  cmd->add_option("--shard", opts->shard,
                  "K/N: only the runs whose index in the plan is K-1 mod N; shards 1/N..N/N "
                  "together are the whole sweep");
  cmd->add_option("--world", opts->world,
                  "world preset of every run: default or paper (overrides the plan's world)");
  cmd->add_option("--budget", opts->budget,
                  "joint environment steps per run (overrides the plan's budget)")
      ->check(WholeNumberIn(1, config::kMaxBudget));
  cmd->footer(
      "A run is finished when its summary.json exists and records the config hash of this "
      "plan's run (its resolved config, policy and results version); a run finished with "
      "another config is run again. Ctrl-C or SIGTERM stops between two "
      "rollouts: finished runs stay, the interrupted ones are redone by the same command. "
      "Exit status 0 when every run has finished, 130 when stopped.");
  return Bind(cmd, opts, &RunSweep);
}

}  // namespace dcada::cli
