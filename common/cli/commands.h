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

}  // namespace dcada::cli
