#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dcada::sweep {

/// One run of a sweep: the names that identify it (its directory and its summary.json).
struct RunSpec {
  std::string env;
  std::string level;
  std::string method;
  std::string ablation = "none";
  std::string stress = "clean";
  std::uint64_t seed = 0;

  /// "<env>/<level>/<method>[-<ablation>]/<stress>/seed<N>" (no ablation part for "none")
  std::string Id() const;
  /// the run's directory under a sweep's output directory: "runs/" + Id()
  std::filesystem::path RelativeDir() const;
  bool operator==(const RunSpec&) const = default;
};

/// One cross product of a plan: every env x level x method x ablation x stress x seed.
struct Product {
  std::vector<std::string> envs, levels, methods;
  std::vector<std::string> ablations{"none"};
  std::vector<std::string> stresses{"clean"};
  std::vector<std::uint64_t> seeds;
};

/// A validated sweep plan (dcada.schema.SweepPlan, common/schema/sweep_plan.proto).
struct Plan {
  std::string name;
  std::string description;
  std::optional<std::uint64_t> budget;          ///< joint steps per run; default the experiment's
  std::optional<std::filesystem::path> config;  ///< ExperimentConfig for every run, resolved
  std::optional<std::string> world;  ///< world preset of every run; default the experiment's
  std::vector<Product> products;
  std::string source;  ///< where the plan was read from (file name)
  std::string text;    ///< the plan file as written, for sweep.json
};

/// Reads and validates a plan file. A relative `config` is resolved against the plan's
/// directory. Throws config::ConfigError naming file:line:column, the field and the allowed
/// values (the same form as every other config).
Plan LoadPlan(const std::filesystem::path& file);

/// The same from text; `source` names it in errors, `base_dir` resolves a relative `config`.
Plan LoadPlanText(std::string_view text, std::string_view source,
                  const std::filesystem::path& base_dir = {});

/// The runs of a plan in order: products as listed, each as env, level, method, ablation,
/// stress, seed (the last varying fastest). A run that an earlier product already lists is
/// dropped, so every run appears once.
std::vector<RunSpec> ExpandPlan(const Plan& plan);

/// A deterministic part of a sweep: runs whose index i (in ExpandPlan's order) has
/// i mod count == index - 1. Shards 1/N .. N/N partition the sweep.
struct Shard {
  int index = 1;  ///< 1-based
  int count = 1;
  bool Contains(std::size_t run_index) const {
    return run_index % static_cast<std::size_t>(count) == static_cast<std::size_t>(index - 1);
  }
};

/// Parses "K/N" with 1 <= K <= N; throws std::invalid_argument starting "--shard: ".
Shard ParseShard(std::string_view text);

/// The runs of the shard, in order.
std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, const Shard& shard);

}  // namespace dcada::sweep
