#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "common/config/experiment.h"

namespace dcada::cli {

/// Flags shared by the commands that build an experiment (--config, --env, --level, ...).
struct ExperimentFlags {
  std::string config_file;
  std::string env;
  std::string level;
  std::string stress;
  std::optional<std::uint64_t> seed;
  std::optional<std::filesystem::path> ConfigPath() const;
  /// flags left empty keep the file's (or the embedded default's) value
  config::Overrides ToOverrides() const;
};

/// Adds --config, --env, --level and --stress (and --seed when with_seed) to a subcommand.
void AddExperimentFlags(CLI::App* cmd, ExperimentFlags* flags, bool with_seed);

struct DescribeOptions {
  ExperimentFlags experiment;
};
/// `dcada describe`: the observation layout and the team's sensor suites as JSON.
int RunDescribe(const DescribeOptions& opts, std::ostream& out);

struct RolloutOptions {
  ExperimentFlags experiment;
  std::string checkpoint;  ///< overrides the experiment's checkpoint
  bool random_policy = false;
  bool zero_action = false;
  int episodes = 10;
  std::string format = "jsonl";  ///< jsonl or table
  std::string out_file;          ///< also write the JSON lines here (atomically)
};
/// `dcada rollout`: runs the frozen policy; one JSON line per episode and a summary line.
int RunRollout(const RolloutOptions& opts, std::ostream& out);

struct PretrainOptions {
  std::string env;
  std::string level = "H0";
  std::int64_t steps = 20'000'000;
  std::uint64_t seed = 0;
  std::string out;
  std::string curve;  ///< default: <out>.curve.csv
  int num_envs = 16;
  int n_steps = 32;
  float learning_rate = 3e-4F;
  double entropy_coef = 0.01;
  int threads = 2;
  int eval_episodes = 100;
  std::uint64_t eval_seed = 1000;
  std::int64_t eval_every = 500'000;  ///< steps between validations (model selection)
  int validation_episodes = 16;
  std::uint64_t validation_seed = 2000;
  double progress_seconds = 10.0;
  std::string command_line;  ///< recorded in the checkpoint's provenance
};
/// `dcada pretrain`: A2C under H0, a checkpoint with provenance and a training curve.
int RunPretrain(const PretrainOptions& opts, std::ostream& out);

struct RunOptions {
  ExperimentFlags experiment;
  std::string method;                   ///< overrides the experiment's method
  std::string ablation;                 ///< overrides the method's ablation
  std::optional<std::uint64_t> budget;  ///< joint environment steps
  std::string checkpoint;               ///< overrides the experiment's checkpoint
  std::string out;                      ///< result directory
  double progress_seconds = 10.0;       ///< seconds between progress lines on stderr (0: none)
  std::string command_line;             ///< recorded in metadata.json
};
/// `dcada run`: one budgeted experiment in this process; writes DIR/metadata.json,
/// DIR/episodes.jsonl and DIR/summary.json (last) and prints the summary as one JSON line.
int RunRun(const RunOptions& opts, std::ostream& out);

}  // namespace dcada::cli
