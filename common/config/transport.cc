#include "common/config/transport.h"

#include <algorithm>
#include <string>

#include "common/config/config_error.h"
#include "common/config/embedded_files.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/embedded_tables.h"
#include "common/config/internal/text_source.h"
#include "common/config/internal/transport_fields.h"

namespace dcada::config {
namespace {

using internal::Checker;
using R = internal::RealRange;

constexpr std::string_view kQosPath = "configs/transport/qos.pbtxt";
constexpr std::string_view kProfileDir = "configs/transport/";
constexpr std::string_view kXml = ".xml";

QosProfile QosFromChecked(const Checker& p) {
  QosProfile q;
  q.name = p.String("name");
  q.reliability = p.OneOf("reliability", {"reliable", "best_effort"}) == "reliable"
                      ? Reliability::kReliable
                      : Reliability::kBestEffort;
  q.history_depth = static_cast<int>(p.Int("history_depth", {0, 100000}));
  q.durability = p.OneOf("durability", {"volatile", "transient_local"}) == "volatile"
                     ? Durability::kVolatile
                     : Durability::kTransientLocal;
  // a deadline of exactly 0 has crashed Cyclone DDS (upstream issue 1609): 0 means "none" here
  // and is never passed on
  q.deadline_ms = p.Real("deadline_ms", R::Closed(0.0, 3.6e6));
  q.liveliness_lease_ms = p.Real("liveliness_lease_ms", R::Closed(0.0, 3.6e6));
  q.latency_budget_ms = p.Real("latency_budget_ms", R::Closed(0.0, 3.6e6));
  q.max_blocking_ms = p.Real("max_blocking_ms", R::Closed(0.0, 3.6e6));
  if (q.reliability == Reliability::kReliable && q.max_blocking_ms <= 0.0) {
    p.Fail("max_blocking_ms", "must be positive for a reliable profile");
  }
  return q;
}

struct QosTableData {
  internal::Parsed<schema::QosTable> parsed;
  std::vector<QosProfile> profiles;
};

const QosTableData& QosTable() {
  static const QosTableData table = [] {
    QosTableData t{internal::ParseEmbedded<schema::QosTable>(kQosPath), {}};
    const internal::Locator locator(internal::RootLayer(t.parsed));
    const Checker root(locator, t.parsed.message);
    if (root.Size("profile") == 0) root.Fail("profile", "no QoS profile given");
    for (int i = 0; i < root.Size("profile"); ++i) {
      QosProfile q = QosFromChecked(root.Child("profile", i));
      if (q.name.empty()) root.Child("profile", i).Fail("name", "must not be empty");
      for (const QosProfile& other : t.profiles) {
        if (other.name == q.name) root.Child("profile", i).Fail("name", "duplicate name");
      }
      t.profiles.push_back(std::move(q));
    }
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> TransportProfileNames() {
  std::vector<std::string> names;
  for (std::string_view path : EmbeddedFileNames()) {
    if (path.substr(0, kProfileDir.size()) != kProfileDir) continue;
    if (path.size() < kXml.size() || path.substr(path.size() - kXml.size()) != kXml) continue;
    path.remove_prefix(kProfileDir.size());
    path.remove_suffix(kXml.size());
    names.emplace_back(path);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string_view TransportProfileXml(std::string_view name) {
  std::string path(kProfileDir);
  path.append(name).append(kXml);
  const auto text = EmbeddedFile(path);
  if (!text || name.find('/') != std::string_view::npos) {
    std::string msg = "unknown transport profile '";
    msg.append(name).append("'; allowed: ").append(internal::JoinNames(TransportProfileNames()));
    throw ConfigError(msg);
  }
  return *text;
}

std::vector<std::string> QosProfileNames() {
  std::vector<std::string> names;
  for (const QosProfile& q : QosTable().profiles) names.push_back(q.name);
  return names;
}

QosProfile LoadQosProfile(std::string_view name) {
  for (const QosProfile& q : QosTable().profiles) {
    if (q.name == name) return q;
  }
  std::string msg = "unknown QoS profile '";
  msg.append(name).append("'; allowed: ").append(internal::JoinNames(QosProfileNames()));
  throw ConfigError(msg);
}

std::string_view FallbackName(Fallback fallback) {
  return fallback == Fallback::kZero ? "zero" : "hold";
}

namespace internal {

TransportParams ResolveTransport(const Checker& c) {
  TransportParams t;
  ResolveCyclone(c, &t);
  t.world = LoadQosProfile(c.OneOf("world_qos", QosProfileNames()));
  t.team = LoadQosProfile(c.OneOf("team_qos", QosProfileNames()));
  t.logger = LoadQosProfile(c.OneOf("logger_qos", QosProfileNames()));
  // the team and logger channels carry the protocol's state: losing a message there would
  // desynchronise the robots, so they must be reliable
  if (t.team.reliability != Reliability::kReliable) {
    c.Fail("team_qos", "'" + t.team.name + "' is best effort; the team channel must be reliable");
  }
  if (t.logger.reliability != Reliability::kReliable) {
    c.Fail("logger_qos",
           "'" + t.logger.name + "' is best effort; the logger channel must be reliable");
  }
  t.action_timeout_ms = c.Real("action_timeout_ms", R::Closed(0.0, 60000.0));
  t.resend_ms = c.Real("resend_ms", R::Closed(0.0, 60000.0));
  if (t.world.reliability == Reliability::kBestEffort && t.action_timeout_ms <= 0.0 &&
      t.resend_ms <= 0.0) {
    c.Fail("action_timeout_ms", "must be positive with a best-effort world channel ('" +
                                    t.world.name +
                                    "') unless resend_ms is: a lost observation or action would "
                                    "stall the step");
  }
  t.fallback = c.OneOf("fallback", {"zero", "hold"}) == "zero" ? Fallback::kZero : Fallback::kHold;
  t.robot_timeout_s = c.Real("robot_timeout_s", R::LeftOpen(0.0, 3600.0));
  t.discovery_timeout_s = c.Real("discovery_timeout_s", R::LeftOpen(0.0, 3600.0));
  t.stall_timeout_s = c.Real("stall_timeout_s", R::LeftOpen(0.0, 86400.0));
  t.liveliness_lease_s = c.Real("liveliness_lease_s", R::Closed(0.05, 3600.0));
  t.hang_timeout_s = c.Real("hang_timeout_s", R::Closed(0.0, 86400.0));
  t.restarts_per_process = static_cast<int>(c.Int("restarts_per_process", {0, 1000}));
  if (t.action_timeout_ms / 1000.0 >= t.robot_timeout_s) {
    c.Fail("action_timeout_ms", "must be below robot_timeout_s");
  }
  return t;
}

schema::TransportConfig TransportToProto(const TransportParams& t) {
  schema::TransportConfig p;
  CycloneToProto(t, &p);
  p.set_world_qos(t.world.name);
  p.set_team_qos(t.team.name);
  p.set_logger_qos(t.logger.name);
  p.set_action_timeout_ms(t.action_timeout_ms);
  p.set_resend_ms(t.resend_ms);
  p.set_fallback(std::string(FallbackName(t.fallback)));
  p.set_robot_timeout_s(t.robot_timeout_s);
  p.set_discovery_timeout_s(t.discovery_timeout_s);
  p.set_stall_timeout_s(t.stall_timeout_s);
  p.set_liveliness_lease_s(t.liveliness_lease_s);
  p.set_hang_timeout_s(t.hang_timeout_s);
  p.set_restarts_per_process(t.restarts_per_process);
  return p;
}

}  // namespace internal
}  // namespace dcada::config
