#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/config/method_params.h"
#include "common/config/transport.h"
#include "common/sim/params.h"

namespace dcada::config {

/// The largest budget (joint environment steps) of a run.
inline constexpr std::uint64_t kMaxBudget = 1'000'000'000'000ULL;

/// The largest max_batch (protocol::kMaxBatch, the capacity of a batched message).
inline constexpr int kMaxBatch = 16;

/// One fully resolved and validated run configuration.
struct Experiment {
  sim::EnvParams env;
  std::string level;  ///< a level name, or a free label when the config lists its robots
  sim::TeamSensors sensors;
  sim::StressParams stress;
  MethodParams method;
  std::uint64_t seed = 0;
  std::uint64_t budget = 0;   ///< joint environment steps
  std::string checkpoint;     ///< path of the frozen policy, "{env}" already replaced
  TransportParams transport;  ///< DDS profile and QoS (the distributed runtime only)
  /// The most independent rollouts stepped side by side (both runtimes); the results do not
  /// depend on it (docs/PERFORMANCE.md §Batched rollouts).
  int max_batch = 1;
  /// A consistent point every this many nominal episodes (0: none), from which a run can be
  /// resumed or restarted (docs/FAULTS.md §Checkpoints); the results do not depend on it.
  int checkpoint_episodes = 0;
  bool operator==(const Experiment&) const = default;
};

/// What command-line flags set; each given value wins over the config files. Errors in these
/// values name the flag: --env, --world, --level, --stress, --method, --ablation, --seed, --budget,
/// --checkpoint, --max-batch, --checkpoint-episodes.
struct Overrides {
  std::optional<std::string> env;
  std::optional<std::string> world;
  std::optional<std::string> level;
  std::optional<std::string> stress;
  std::optional<std::string> method;
  std::optional<std::string> ablation;
  std::optional<std::uint64_t> seed;
  std::optional<std::uint64_t> budget;
  std::optional<std::string> checkpoint;
  std::optional<int> max_batch;
  std::optional<int> checkpoint_episodes;
  // transport (--transport, --qos, --team-qos, --logger-qos, --action-timeout-ms)
  std::optional<std::string> transport;
  std::optional<std::string> world_qos;
  std::optional<std::string> team_qos;
  std::optional<std::string> logger_qos;
  std::optional<double> action_timeout_ms;
  std::optional<double> resend_ms;
  // the Cyclone DDS configuration (--interface, --peer, --multicast, --max-message-size)
  std::optional<std::string> interface;
  std::optional<std::vector<std::string>> peers;
  std::optional<std::string> multicast;
  std::optional<int> max_message_size;
  // per-topic QoS (--observation-qos, --action-qos, --rollout-qos, --topic-qos TOPIC=PROFILE,
  // --qos-file: relative to the working directory)
  std::optional<std::string> observation_qos;
  std::optional<std::string> action_qos;
  std::optional<std::string> rollout_qos;
  std::vector<std::pair<std::string, std::string>> topic_qos;  ///< replaces the file's list
  std::optional<std::string> qos_file;
};

/// Resolves a run: the embedded configs/experiments/default.pbtxt, then `file` (field-wise;
/// a list given replaces the list), then `overrides`. Then the environment's embedded
/// parameters overridden field-wise by env_params, the sensors of the level (or the file's four
/// robots), the stress condition (overridden by stress_params) and the method with its ablation
/// (overridden by the method fields given). Throws ConfigError on any problem.
Experiment LoadExperiment(const std::optional<std::filesystem::path>& file,
                          const Overrides& overrides = {});

/// The same with the user config given as text; `source` names it in error messages.
Experiment LoadExperimentText(std::string_view text, std::string_view source,
                              const Overrides& overrides = {});

/// What every process of a run must agree on: ExperimentToText without the settings that may
/// differ between hosts (the Cyclone DDS profile, interface, peers, multicast and maximum
/// message size); its SHA-256 is compared across hosts at start-up.
std::string ExperimentIdentityText(const Experiment& experiment);

/// The complete resolved config as protobuf text (dcada.schema.ExperimentConfig), for run
/// metadata: LoadExperimentText of it gives back an equal Experiment.
std::string ExperimentToText(const Experiment& experiment);

}  // namespace dcada::config
