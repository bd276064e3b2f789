#pragma once
// A launch plan: which of a run's six processes run on which host (docs/DISTRIBUTED.md
// §Across hosts). Loaded and checked here; dcada launch --plan FILE --host NAME starts the
// roles of one host.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dcada::launch {

struct PlanHost {
  std::string name;
  std::vector<std::string> roles;  ///< process names (protocol/topics.h): sim_server, robot0, ...
  std::string interface;           ///< empty: the transport's
  std::vector<std::string> capture;
};

struct LaunchPlan {
  std::filesystem::path source;      ///< the plan file
  std::filesystem::path experiment;  ///< resolved against the plan's directory
  std::optional<int> domain;
  std::string transport = "udp";
  std::vector<std::string> peers;
  std::string multicast;
  std::vector<PlanHost> hosts;

  /// The host named `name`; throws std::invalid_argument naming the plan's hosts otherwise.
  const PlanHost& Host(const std::string& name) const;
  /// The host that runs process `role`.
  const PlanHost& HostOf(const std::string& role) const;
};

/// The six process names of a run in start order.
std::vector<std::string> RunRoles();

/// Reads and checks a plan: every role on exactly one host, host names unique, the experiment
/// file present; throws config::ConfigError naming the file, line and field.
LaunchPlan LoadLaunchPlan(const std::filesystem::path& file);
LaunchPlan LoadLaunchPlanText(std::string_view text, const std::filesystem::path& source);

}  // namespace dcada::launch
