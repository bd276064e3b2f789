#include "common/cli/commands.h"

namespace dcada::cli {

void AddExperimentFlags(CLI::App* cmd, ExperimentFlags* flags, bool with_seed) {
  cmd->add_option("--config", flags->config_file,
                  "experiment config (protobuf text, see configs/experiments/); flags override it")
      ->check(CLI::ExistingFile);
  cmd->add_option("--env", flags->env, "environment: warehouse, search_rescue or mapping");
  cmd->add_option("--level", flags->level, "heterogeneity level: H0, H1, H2 or H3");
  cmd->add_option("--stress", flags->stress,
                  "observation stress: clean, noise, dropout, delay or combined");
  if (with_seed) cmd->add_option("--seed", flags->seed, "run seed (episode seeds derive from it)");
}

std::optional<std::filesystem::path> ExperimentFlags::ConfigPath() const {
  if (config_file.empty()) return std::nullopt;
  return std::filesystem::path(config_file);
}

config::Overrides ExperimentFlags::ToOverrides() const {
  config::Overrides o;
  if (!env.empty()) o.env = env;
  if (!level.empty()) o.level = level;
  if (!stress.empty()) o.stress = stress;
  if (seed) o.seed = *seed;
  return o;
}

}  // namespace dcada::cli
