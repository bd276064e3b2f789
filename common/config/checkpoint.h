#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/nn/policy.h"
#include "common/sim/params.h"

namespace dcada::config {

/// Value of the checkpoint's format field; other values are refused.
inline constexpr std::string_view kCheckpointFormat = "dcada.checkpoint.v1";

/// A checkpoint that cannot be written, read or used for the expected environment. The message
/// starts with the file's path; a layout mismatch reads
///   "<file>: checkpoint is for environment 'warehouse' (layout warehouse:pos@0+2,...;
///    obs_dim 73) but 'mapping' expects layout mapping:pos@0+2,...; obs_dim 70".
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a checkpoint was trained for and how.
struct CheckpointMeta {
  std::string env;                ///< sim::EnvName of the environment
  std::string world = "default";  ///< the world preset it was trained in (config::WorldNames)
  std::string layout;             ///< sim::ObsLayout::Describe() of that environment
  std::uint64_t layout_hash = 0;  ///< sim::ObsLayout::Hash()
  std::string command;            ///< the command line that produced it
  std::uint64_t seed = 0;
  std::uint64_t steps = 0;  ///< environment steps of training
  std::string git_revision;
  std::string created_utc;  ///< ISO 8601, e.g. "2026-01-31T12:00:00Z"
  std::map<std::string, double> metrics;
  std::string notes;
  bool operator==(const CheckpointMeta&) const = default;
};

/// Metadata for `env` in world preset `world` (name, layout and hash filled in) created now.
CheckpointMeta MakeMeta(sim::EnvKind env, std::string command, std::uint64_t seed,
                        std::uint64_t steps, std::string_view world = "default");

/// Writes policy, metadata and the optional value network as binary protobuf, atomically (a
/// temporary file in the same directory, then a rename); creates missing parent directories.
/// Writes the content hash (docs/CONFIG.md §Checkpoints). Throws CheckpointError if meta does not
/// describe an environment's layout that matches the policy's obs_dim, a weight is not finite,
/// or on an I/O error.
void SaveCheckpoint(const std::filesystem::path& file, const nn::Policy& policy,
                    const CheckpointMeta& meta, const std::vector<nn::NamedTensor>& value = {});

struct LoadedCheckpoint {
  nn::Policy policy;
  CheckpointMeta meta;
  std::vector<nn::NamedTensor> value;  ///< empty if none was saved
  std::string content_sha256;          ///< the verified content hash (64 lowercase hex digits)
};

/// Reads a checkpoint and verifies its format, that every weight is finite, its content hash
/// (SHA-256 of a canonical serialization of every other field, docs/CONFIG.md §Checkpoints),
/// and its environment, layout text and hash and obs_dim against
/// sim::ObsLayout::For(expected_env), and its world preset against expected_world; throws
/// CheckpointError on any mismatch, a missing content hash, or an unreadable or corrupt file, e.g.
///   "<file>: checkpoint was trained in world preset 'paper' (environment 'mapping', layout ...)
///    but this run uses world 'default' (...); give --world paper or that world's checkpoint"
///   "<file>: content hash does not match: expected 3f5a0c1d9e2b..., found 77b0e41c5a90...; ..."
///   "<file>: policy tensor 'l1.w' has a non-finite value (nan) at index 17".
LoadedCheckpoint LoadCheckpoint(const std::filesystem::path& file, sim::EnvKind expected_env,
                                std::string_view expected_world = "default");

/// Only the metadata, without any environment check (to inspect a file); the content is checked
/// as by LoadCheckpoint.
CheckpointMeta ReadCheckpointMeta(const std::filesystem::path& file);

/// Adds the content hash to a checkpoint written before checkpoints carried one, leaving every
/// other field as it is (the rewritten file is what SaveCheckpoint would write). Returns false
/// and changes nothing when the file already has a hash that matches; throws CheckpointError
/// when its hash does not match, a weight is not finite, or it cannot be read or written.
bool RehashCheckpoint(const std::filesystem::path& file);

}  // namespace dcada::config
