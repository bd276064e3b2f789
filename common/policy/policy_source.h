#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "common/config/experiment.h"
#include "common/nn/policy.h"

namespace dcada::policy {

/// The frozen policy a command or a robot node runs, and where it came from.
struct PolicySource {
  std::unique_ptr<nn::Policy> policy;  ///< null for the zero-action reference
  std::string description;             ///< e.g. "checkpoint /path/checkpoints/mapping.pb"
  std::string content_sha256;          ///< the checkpoint's content hash; empty without one
};

/// Which policy to run besides the experiment's checkpoint.
enum class PolicyChoice { kCheckpoint, kRandomInit, kZeroAction };

/// A relative checkpoint path is looked up in the working directory, then under $DCADA_HOME
/// (default: the source tree this binary was built from). Returns nullopt when neither exists.
std::optional<std::filesystem::path> FindCheckpoint(const std::filesystem::path& path);

/// "checkpoint <path>" for a checkpoint found, else "random-init(seed=<seed>)": the
/// description ResolvePolicy gives, for processes that load the policy elsewhere.
std::string DescribePolicy(const std::optional<std::filesystem::path>& checkpoint,
                           std::uint64_t seed);

/// The content hash of the checkpoint ResolvePolicy(exp, kCheckpoint, ...) loads (verified);
/// empty when there is none (the policy initialised from the seed).
std::string CheckpointContentHash(const config::Experiment& exp);

/// Resolves the policy of an experiment. kCheckpoint loads exp.checkpoint; when that file does
/// not exist and it is the default shipped path ("checkpoints/<env>.pb", not set by the user),
/// the policy initialised from the run seed is used instead and said so in the log; a missing
/// checkpoint that the user named is an error.
PolicySource ResolvePolicy(const config::Experiment& exp, PolicyChoice choice,
                           bool checkpoint_named_by_user);

}  // namespace dcada::policy
