// `dcada run`: one budgeted experiment in this process
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <stdexcept>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/policy_source.h"
#include "common/cli/subcommand.h"
#include "common/core/atomic_file.h"
#include "common/launch/run_dir.h"
#include "common/results/results.h"
#include "common/runtime/run_experiment.h"
#include "common/sim/params.h"

namespace dcada::cli {

bool AnyExperimentFlag(const RunOptions& r) {
  const ExperimentFlags& e = r.experiment;
  return !e.config_file.empty() || !e.env.empty() || !e.level.empty() || !e.stress.empty() ||
         e.seed || !r.method.empty() || !r.ablation.empty() || r.budget || !r.checkpoint.empty() ||
         r.max_batch || r.checkpoint_episodes || r.overwrite;
}

int RunRun(const RunOptions& opts, std::ostream& out) {
  namespace fs = std::filesystem;
  const bool resume = !opts.resume.empty();
  if (resume && (AnyExperimentFlag(opts) || (!opts.out.empty() && opts.out != opts.resume))) {
    throw std::invalid_argument("--resume continues the experiment recorded in " +
                                (fs::path(opts.resume) / "experiment.pbtxt").string() +
                                "; give it alone (no experiment flags, --out or --overwrite)");
  }
  if (!resume && opts.out.empty()) {
    throw std::invalid_argument("--out: a result directory is required (or --resume DIR)");
  }
  const std::string dir = resume ? opts.resume : opts.out;
  const fs::path recorded = fs::path(dir) / "experiment.pbtxt";
  if (resume && !fs::exists(recorded)) {
    throw std::invalid_argument("--resume " + dir + ": " + recorded.string() +
                                " is missing: not the directory of a dcada run");
  }
  if (resume && fs::exists(fs::path(dir) / "summary.json")) {
    spdlog::info("run: {} is a finished run; nothing to resume", dir);
    std::ifstream summary(fs::path(dir) / "summary.json");
    out << nlohmann::ordered_json::parse(summary).dump() << "\n";
    return 0;
  }
  const config::Experiment exp =
      resume ? config::LoadExperiment(recorded, {})
             : config::LoadExperiment(opts.experiment.ConfigPath(), opts.ToOverrides());
  const PolicySource source =
      ResolvePolicy(exp, PolicyChoice::kCheckpoint, !opts.checkpoint.empty());
  // held until the results are written: a second run into the same directory fails at once
  const launch::RunDirClaim claim(dir, opts.overwrite, resume ? "--resume" : "--out", resume);
  if (!resume) core::WriteFileAtomic(recorded, config::ExperimentToText(exp));
  spdlog::info("run: {} {} {} {} ({}) seed {} budget {} with {} -> {}", sim::EnvName(exp.env.kind),
               exp.level, config::MethodName(exp.method.kind), exp.method.ablation, exp.stress.name,
               exp.seed, exp.budget, source.description, dir);

  // progress on stderr at most every progress_seconds, with an ETA from the steps so far
  runtime::RunCallbacks callbacks;
  double next_report = opts.progress_seconds;
  if (opts.progress_seconds > 0.0) {
    callbacks.on_progress = [&](const runtime::RunProgress& p) {
      if (p.wall_seconds < next_report) return;
      next_report = p.wall_seconds + opts.progress_seconds;
      const double rate = static_cast<double>(p.steps_used) / p.wall_seconds;
      const double eta = rate > 0.0 ? static_cast<double>(p.budget - p.steps_used) / rate : 0.0;
      spdlog::info("run: {}/{} steps, {} nominal episodes, {:.0f} steps/s, ETA {:.0f} s",
                   p.steps_used, p.budget, p.nominal_episodes, rate, eta);
    };
  }
  runtime::RunInfo info;
  info.command_line = opts.command_line;
  info.policy_source = source.description;
  info.policy_sha256 = source.content_sha256;
  runtime::JournalOptions journal;
  journal.write = true;
  journal.resume = resume;
  const runtime::RunSummary summary =
      runtime::RunExperiment(exp, *source.policy, dir, callbacks, info, journal);
  spdlog::info("run: {} nominal episodes in {:.1f} s ({:.0f} steps/s); results in {}",
               summary.episodes, summary.wall_seconds, summary.steps_per_second, dir);
  out << nlohmann::ordered_json::parse(runtime::SummaryJson(summary)).dump() << "\n";
  return 0;
}

Subcommand RegisterRun(CLI::App& app) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "one budgeted experiment in this process; writes summary.json, episodes.jsonl and "
      "metadata.json");
  AddRunFlags(*cmd, opts.get());
  cmd->add_option("--out", opts->out, "result directory");
  cmd->add_option("--resume", opts->resume,
                  "continue the stopped run in DIR from the newest checkpoint of its journal; it "
                  "ends identical to an undisturbed run (docs/FAULTS.md)")
      ->check(CLI::ExistingDirectory);
  AddOverwriteFlag(*cmd, opts.get());
  cmd->add_option("--progress-seconds", opts->progress_seconds,
                  "seconds between progress lines on stderr (0: none)")
      ->check(NonNegative())
      ->capture_default_str();
  return Bind(cmd, opts, &RunRun);
}

}  // namespace dcada::cli
