#include "common/launch/plan.h"

#include <algorithm>
#include <stdexcept>

#include "common/config/config_error.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/locator.h"
#include "common/config/internal/text_source.h"
#include "common/config/transport.h"
#include "common/launch/domain.h"
#include "common/protocol/messages.h"
#include "common/protocol/topics.h"
#include "common/schema/launch_plan.pb.h"

namespace dcada::launch {
namespace {

using config::internal::Checker;
using config::internal::Presence;

}  // namespace

std::vector<std::string> RunRoles() {
  std::vector<std::string> roles{protocol::kSimProcess};
  for (int r = 0; r < protocol::kNumRobots; ++r) roles.push_back(protocol::RobotProcess(r));
  roles.emplace_back(protocol::kCoordinatorProcess);
  return roles;
}

const PlanHost& LaunchPlan::Host(const std::string& name) const {
  for (const PlanHost& h : hosts) {
    if (h.name == name) return h;
  }
  std::string names;
  for (const PlanHost& h : hosts) names += (names.empty() ? "" : ", ") + h.name;
  throw std::invalid_argument("--host " + name + ": the plan " + source.string() +
                              " has no such host; its hosts: " + names);
}

const PlanHost& LaunchPlan::HostOf(const std::string& role) const {
  for (const PlanHost& h : hosts) {
    if (std::find(h.roles.begin(), h.roles.end(), role) != h.roles.end()) return h;
  }
  throw std::logic_error("no host runs " + role);  // LoadLaunchPlan checked every role
}

LaunchPlan LoadLaunchPlanText(std::string_view text, const std::filesystem::path& source) {
  const auto parsed = config::internal::ParseTextAs<schema::LaunchPlan>(text, source.string());
  const config::internal::Locator locator(
      {parsed.source, &parsed.message, parsed.tree.get(), "", false});
  const Checker check(locator, parsed.message);
  LaunchPlan plan;
  plan.source = source;
  const std::string experiment = check.String("experiment");
  plan.experiment = std::filesystem::path(experiment).is_absolute()
                        ? std::filesystem::path(experiment)
                        : source.parent_path() / experiment;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(plan.experiment, ec)) {
    check.Fail("experiment", "'" + plan.experiment.string() +
                                 "': no such file (relative paths are read from the plan's "
                                 "directory; every host needs its own copy)");
  }
  if (check.Has("domain")) plan.domain = static_cast<int>(check.Int("domain", {0, kMaxDomainId}));
  if (check.Has("transport")) plan.transport = check.String("transport");
  plan.peers = check.Strings("peer");
  plan.multicast = check.OneOf("multicast", {"", "on", "off"}, Presence::kOptional);
  const std::vector<std::string> roles = RunRoles();
  std::vector<std::string> placed;
  if (check.Size("host") == 0) check.Fail("host", "no host block; list every host of the run");
  for (int i = 0; i < check.Size("host"); ++i) {
    const Checker h = check.Child("host", i);
    PlanHost host;
    host.name = h.String("name");
    if (host.name.empty()) h.Fail("name", "must not be empty");
    for (const PlanHost& other : plan.hosts) {
      if (other.name == host.name) h.Fail("name", "duplicate host name '" + host.name + "'");
    }
    host.roles = h.Strings("role");
    for (int k = 0; k < static_cast<int>(host.roles.size()); ++k) {
      const std::string& role = host.roles[static_cast<std::size_t>(k)];
      if (std::find(roles.begin(), roles.end(), role) == roles.end()) {
        h.FailAt("role", k,
                 "unknown role '" + role + "'; allowed: " + config::internal::JoinNames(roles));
      }
      if (std::find(placed.begin(), placed.end(), role) != placed.end()) {
        h.FailAt("role", k, "'" + role + "' is already on another host (each role runs once)");
      }
      placed.push_back(role);
    }
    host.interface = h.String("interface", Presence::kOptional);
    host.capture = h.Strings("capture");
    plan.hosts.push_back(std::move(host));
  }
  for (const std::string& role : roles) {
    if (std::find(placed.begin(), placed.end(), role) == placed.end()) {
      check.Fail("host", "no host runs '" + role + "'; every role of a run needs one");
    }
  }
  return plan;
}

LaunchPlan LoadLaunchPlan(const std::filesystem::path& file) {
  return LoadLaunchPlanText(config::internal::ReadTextFile(file), file);
}

}  // namespace dcada::launch
