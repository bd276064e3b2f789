#include "common/policy/policy_source.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <stdexcept>

#include "common/config/checkpoint.h"
#include "common/config/tables.h"

namespace dcada::policy {

std::optional<std::filesystem::path> FindCheckpoint(const std::filesystem::path& path) {
  if (std::filesystem::exists(path)) return path;
  if (path.is_absolute()) return std::nullopt;
  const char* home = std::getenv("DCADA_HOME");
  const std::filesystem::path root = home != nullptr ? home : DCADA_SOURCE_DIR;
  if (std::filesystem::exists(root / path)) return root / path;
  return std::nullopt;
}

std::string DescribePolicy(const std::optional<std::filesystem::path>& checkpoint,
                           std::uint64_t seed) {
  if (checkpoint) return "checkpoint " + checkpoint->string();
  return "random-init(seed=" + std::to_string(seed) + ")";
}

std::string CheckpointContentHash(const config::Experiment& exp) {
  const std::optional<std::filesystem::path> path = FindCheckpoint(exp.checkpoint);
  if (!path) return "";
  return config::LoadCheckpoint(*path, exp.env.kind, exp.env.world).content_sha256;
}

PolicySource ResolvePolicy(const config::Experiment& exp, PolicyChoice choice,
                           bool checkpoint_named_by_user) {
  PolicySource src;
  if (choice == PolicyChoice::kZeroAction) {
    src.description = "zero-action";
    return src;
  }
  const sim::EnvKind env = exp.env.kind;
  std::optional<std::filesystem::path> path;
  if (choice == PolicyChoice::kCheckpoint) {
    path = FindCheckpoint(exp.checkpoint);
    const std::string shipped = config::ShippedCheckpoint(env, exp.env.world);
    if (!path && (checkpoint_named_by_user || exp.checkpoint != shipped)) {
      throw std::runtime_error(exp.checkpoint + ": checkpoint not found (looked in the working " +
                               "directory and under $DCADA_HOME or the source tree)");
    }
    if (!path) {
      spdlog::info("no shipped checkpoint {} yet; using the policy initialised from seed {}",
                   shipped, exp.seed);
    }
  }
  if (!path) {
    nn::PolicyArch arch;
    arch.obs_dim = sim::ObsLayout::For(env).dim();
    src.policy = std::make_unique<nn::Policy>(nn::Policy::Random(arch, exp.seed));
    src.description = DescribePolicy(std::nullopt, exp.seed);
    return src;
  }
  config::LoadedCheckpoint loaded = config::LoadCheckpoint(*path, env, exp.env.world);
  src.policy = std::make_unique<nn::Policy>(std::move(loaded.policy));
  src.description = DescribePolicy(path, exp.seed);
  src.content_sha256 = loaded.content_sha256;
  return src;
}

}  // namespace dcada::policy
