#pragma once
// The transport variants of `dcada qos-sweep` (configs/transport/qos_sweep.pbtxt,
// dcada.schema.QosSweepPlan) and the selection of some of them by name.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/experiment.h"

namespace dcada::sweep {

/// One variant: the transport fields it sets (unset: the base experiment's value).
struct QosVariant {
  std::string name;
  std::string description;
  std::optional<std::string> transport, world_qos, team_qos, logger_qos;
  std::optional<double> action_timeout_ms;
  std::optional<std::string> security;  ///< DDS Security of the launch (not an experiment field)

  /// The variant's fields as experiment overrides (on top of `base`).
  config::Overrides Apply(config::Overrides base) const;
};

struct QosPlan {
  std::optional<std::uint64_t> budget;
  std::vector<QosVariant> variants;
  std::string source;
};

/// Reads and validates a variants file; throws config::ConfigError naming file:line, the field
/// and the allowed values (transport profiles, QoS profiles).
QosPlan LoadQosPlan(const std::filesystem::path& file);
QosPlan LoadQosPlanText(std::string_view text, std::string_view source);

/// The variants named in `names` ("a,b,c"), in that order; all of them when names is empty.
/// Throws std::invalid_argument("--profiles: ...") naming an unknown or repeated name and the
/// names the plan has.
std::vector<QosVariant> SelectVariants(const QosPlan& plan, std::string_view names);

}  // namespace dcada::sweep
