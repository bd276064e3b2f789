// the flags shared by the commands that build an experiment, registered once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "common/cli/commands.h"
#include "common/cli/flag_checks.h"
#include "common/cli/subcommand.h"
#include "common/protocol/messages.h"

namespace dcada::cli {

void AddExperimentFlags(CLI::App& cmd, ExperimentFlags* flags, bool with_seed,
                        const std::string& config_flag) {
  cmd.add_option(config_flag, flags->config_file,
                 "experiment config (protobuf text, see configs/experiments/); flags override it")
      ->check(CLI::ExistingFile);
  cmd.add_option("--env", flags->env, "environment: warehouse, search_rescue or mapping");
  cmd.add_option("--world", flags->world,
                 "world preset: default (configs/envs/<env>.pbtxt) or paper (the published "
                 "worlds, configs/envs/paper/; their policies in checkpoints/paper/)");
  cmd.add_option("--level", flags->level, "heterogeneity level: H0, H1, H2 or H3");
  cmd.add_option("--stress", flags->stress,
                 "observation stress: clean, noise, dropout, delay or combined");
  if (with_seed) {
    // (CLI11 alone would take -1 or 2^64 and wrap or saturate them to 18446744073709551615)
    cmd.add_option("--seed", flags->seed, "run seed (episode seeds derive from it)")
        ->check(WholeNumberOf<std::uint64_t>());
  }
}

void AddRunFlags(CLI::App& cmd, RunOptions* run, const std::string& config_flag) {
  AddExperimentFlags(cmd, &run->experiment, /*with_seed=*/true, config_flag);
  cmd.add_option("--method", run->method,
                 "method: dcada, shared, obs_norm, random_perturb or local_ft");
  cmd.add_option("--ablation", run->ablation,
                 "dcada ablation: no_crn, m1, m4, always_best, short_tc or long_tc");
  cmd.add_option("--budget", run->budget, "joint environment steps of the run")
      ->check(WholeNumberIn(1, config::kMaxBudget));
  cmd.add_option("--checkpoint", run->checkpoint,
                 "policy checkpoint that every robot loads (default: the shipped checkpoint of "
                 "the environment, or the policy initialised from --seed when there is none)");
  cmd.add_option("--max-batch", run->max_batch,
                 "the most independent rollouts stepped side by side, 1..16 (1: one at a time); "
                 "results do not depend on it")
      ->check(WholeNumberIn(1, protocol::kMaxBatch));
  cmd.add_option("--checkpoint-episodes", run->checkpoint_episodes,
                 "a consistent point every this many nominal episodes (0: none), from which "
                 "--resume and restarts continue; results do not depend on it")
      ->check(WholeNumberIn(0, 1000000));
}

void AddOverwriteFlag(CLI::App& cmd, RunOptions* run) {
  cmd.add_flag("--overwrite", run->overwrite,
               "remove the results of an earlier run from --out first (summary.json, "
               "episodes.jsonl, metadata.json, processes.json, experiment.pbtxt, proc/, logs/, "
               "capture.pcap, wire.json, wire.md, security/); without it such a directory is "
               "refused");
}

std::optional<std::filesystem::path> ExperimentFlags::ConfigPath() const {
  if (config_file.empty()) return std::nullopt;
  return std::filesystem::path(config_file);
}

config::Overrides ExperimentFlags::ToOverrides() const {
  config::Overrides o;
  if (!env.empty()) o.env = env;
  if (!world.empty()) o.world = world;
  if (!level.empty()) o.level = level;
  if (!stress.empty()) o.stress = stress;
  if (seed) o.seed = *seed;
  return o;
}

config::Overrides RunOptions::ToOverrides() const {
  config::Overrides o = experiment.ToOverrides();
  if (!method.empty()) o.method = method;
  if (!ablation.empty()) o.ablation = ablation;
  if (budget) o.budget = *budget;
  if (!checkpoint.empty()) o.checkpoint = checkpoint;
  if (max_batch) o.max_batch = *max_batch;
  if (checkpoint_episodes) o.checkpoint_episodes = *checkpoint_episodes;
  return o;
}

}  // namespace dcada::cli
