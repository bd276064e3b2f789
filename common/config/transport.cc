#include "common/config/transport.h"

#include <algorithm>
#include <filesystem>
#include <string>

#include "common/protocol/topics.h"
#include "common/sim/params.h"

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

schema::QosProfileProto QosToProto(const QosProfile& q) {
  schema::QosProfileProto p;
  p.set_name(q.name);
  p.set_reliability(q.reliability == Reliability::kReliable ? "reliable" : "best_effort");
  p.set_history_depth(q.history_depth);
  p.set_durability(q.durability == Durability::kVolatile ? "volatile" : "transient_local");
  p.set_deadline_ms(q.deadline_ms);
  p.set_liveliness_lease_ms(q.liveliness_lease_ms);
  p.set_latency_budget_ms(q.latency_budget_ms);
  p.set_max_blocking_ms(q.max_blocking_ms);
  return p;
}

// adds a user profile: a new name, or a shipped (or earlier) name with its values replaced
void AddProfile(const Checker& entry, std::vector<QosProfile>* profiles) {
  QosProfile q = QosFromChecked(entry);
  if (q.name.empty()) entry.Fail("name", "must not be empty");
  for (QosProfile& p : *profiles) {
    if (p.name == q.name) {
      p = std::move(q);
      return;
    }
  }
  profiles->push_back(std::move(q));
}

// the profiles a run can name: the shipped ones, then qos_file's, then the inline ones (each
// adds a name or replaces one's values)
std::vector<QosProfile> RunProfiles(const Checker& c, const std::filesystem::path& base_dir) {
  std::vector<QosProfile> profiles = QosTable().profiles;
  const std::string file = c.String("qos_file", internal::Presence::kOptional);
  if (!file.empty()) {
    std::filesystem::path path(file);
    if (path.is_relative()) path = base_dir / path;
    const auto parsed = internal::ParseFile<schema::QosTable>(path);
    const internal::Locator locator(internal::RootLayer(parsed));
    const Checker root(locator, parsed.message);
    if (root.Size("profile") == 0) root.Fail("profile", "no QoS profile given");
    for (int i = 0; i < root.Size("profile"); ++i) AddProfile(root.Child("profile", i), &profiles);
  }
  for (int i = 0; i < c.Size("qos_profile"); ++i) AddProfile(c.Child("qos_profile", i), &profiles);
  return profiles;
}

std::vector<std::string> Names(const std::vector<QosProfile>& profiles) {
  std::vector<std::string> names;
  names.reserve(profiles.size());
  for (const QosProfile& q : profiles) names.push_back(q.name);
  return names;
}

const QosProfile& Named(const std::vector<QosProfile>& profiles, const std::string& name) {
  return *std::find_if(profiles.begin(), profiles.end(),
                       [&](const QosProfile& q) { return q.name == name; });
}

bool IsControlTopic(std::string_view topic) {
  return topic == protocol::kControlTopic ||
         topic.substr(0, std::string_view(protocol::kStatusTopicPrefix).size()) ==
             protocol::kStatusTopicPrefix;
}

// the group's profile field of a topic (where a best-effort group profile came from)
std::string_view GroupField(TopicGroup g, const Checker& c) {
  switch (g) {
    case TopicGroup::kObservations:
      return c.Has("observation_qos") ? "observation_qos" : "world_qos";
    case TopicGroup::kActions:
      return c.Has("action_qos") ? "action_qos" : "world_qos";
    case TopicGroup::kRolloutControl:
      return c.Has("rollout_qos") ? "rollout_qos" : "team_qos";
    case TopicGroup::kTeam:
      return "team_qos";
    case TopicGroup::kLogger:
      break;
  }
  return "logger_qos";
}

// the topic's own override in t.topic_qos, or -1
int OverrideIndex(const TransportParams& t, std::string_view topic) {
  for (std::size_t i = 0; i < t.topic_qos.size(); ++i) {
    if (t.topic_qos[i].topic == topic) return static_cast<int>(i);
  }
  return -1;
}

// fails where topic (of group g) got a best-effort profile: its override, else its group's
void CheckReliableTopic(const TransportParams& t, const Checker& c, const std::string& topic,
                        TopicGroup g) {
  const QosProfile& q = TopicQosProfile(t, topic);
  if (q.reliability == Reliability::kReliable) return;
  const std::string group(TopicGroupName(g));
  const int i = OverrideIndex(t, topic);
  if (i >= 0) {
    c.Child("topic_qos", i)
        .Fail("profile", "'" + q.name + "' is best effort; " + topic + " (a " + group +
                             " topic) must be reliable");
  }
  c.Fail(GroupField(g, c), "'" + q.name + "' is best effort; the " + group +
                               (g == TopicGroup::kRolloutControl ? " topic" : " channel") +
                               " must be reliable");
}

// the topic groups that carry the protocol's state must be reliable: a lost return would
// desynchronise the robots, a lost rollout start stall the run, a lost report lose a rollout
void CheckReliable(const TransportParams& t, const Checker& c) {
  for (const TopicGroup g : {TopicGroup::kTeam, TopicGroup::kRolloutControl, TopicGroup::kLogger}) {
    for (const std::string& topic : QosTopicNames()) {
      TopicGroup in = TopicGroup::kTeam;
      if (QosTopicGroup(topic, &in) && in == g) CheckReliableTopic(t, c, topic, g);
    }
  }
}

// a best-effort world topic needs an action timeout or resends, else a lost sample stalls
void CheckWorldTimeouts(const TransportParams& t, const Checker& c) {
  if (t.action_timeout_ms > 0.0 || t.resend_ms > 0.0) return;
  for (const std::string& topic : QosTopicNames()) {
    const QosProfile& q = TopicQosProfile(t, topic);
    if (q.reliability != Reliability::kBestEffort) continue;
    const std::string what = OverrideIndex(t, topic) >= 0
                                 ? "world topic " + topic + " ('" + q.name + "')"
                                 : "world channel ('" + q.name + "')";
    c.Fail("action_timeout_ms", "must be positive with a best-effort " + what +
                                    " unless resend_ms is: a lost observation or action would "
                                    "stall the step");
  }
}

}  // namespace

void QosEvents::Add(const QosEvents& o) {
  offered_deadline_missed += o.offered_deadline_missed;
  requested_deadline_missed += o.requested_deadline_missed;
  liveliness_lost += o.liveliness_lost;
  liveliness_not_alive += o.liveliness_not_alive;
  offered_incompatible_qos += o.offered_incompatible_qos;
  requested_incompatible_qos += o.requested_incompatible_qos;
  if (o.last_policy_id != 0) last_policy_id = o.last_policy_id;
}

std::vector<std::pair<std::string_view, std::int64_t>> QosEvents::Named() const {
  const auto i = [](std::uint64_t v) { return static_cast<std::int64_t>(v); };
  return {{"offered_deadline_missed", i(offered_deadline_missed)},
          {"requested_deadline_missed", i(requested_deadline_missed)},
          {"liveliness_lost", i(liveliness_lost)},
          {"liveliness_not_alive", i(liveliness_not_alive)},
          {"offered_incompatible_qos", i(offered_incompatible_qos)},
          {"requested_incompatible_qos", i(requested_incompatible_qos)},
          {"last_policy_id", last_policy_id}};
}

bool QosEvents::Any() const { return !(*this == QosEvents{}); }

std::vector<std::string> QosTopicNames() {
  std::vector<std::string> names;
  names.reserve(2 * sim::kNumRobots + 6);
  for (int r = 0; r < sim::kNumRobots; ++r) names.push_back(protocol::ObservationTopic(r));
  for (int r = 0; r < sim::kNumRobots; ++r) names.push_back(protocol::ActionTopic(r));
  names.emplace_back(protocol::kRolloutStartTopic);
  for (const char* n : {protocol::kAnnounceTopic, protocol::kReturnTopic, protocol::kDecisionTopic,
                        protocol::kEventTopic}) {
    names.emplace_back(n);
  }
  names.emplace_back(protocol::kReportTopic);
  return names;
}

bool QosTopicGroup(std::string_view topic, TopicGroup* group) {
  const auto starts = [&](const char* prefix) {
    return topic.substr(0, std::string_view(prefix).size()) == prefix;
  };
  const std::vector<std::string> names = QosTopicNames();
  if (std::find(names.begin(), names.end(), topic) == names.end()) return false;
  if (starts(protocol::kObservationTopicPrefix)) {
    *group = TopicGroup::kObservations;
  } else if (starts(protocol::kActionTopicPrefix)) {
    *group = TopicGroup::kActions;
  } else if (topic == protocol::kRolloutStartTopic) {
    *group = TopicGroup::kRolloutControl;
  } else if (starts(protocol::kTeamTopicPrefix)) {
    *group = TopicGroup::kTeam;
  } else {
    *group = TopicGroup::kLogger;
  }
  return true;
}

std::string_view TopicGroupName(TopicGroup group) {
  switch (group) {
    case TopicGroup::kObservations:
      return "observation";
    case TopicGroup::kActions:
      return "action";
    case TopicGroup::kRolloutControl:
      return "rollout control";
    case TopicGroup::kTeam:
      return "team";
    case TopicGroup::kLogger:
      break;
  }
  return "logger";
}

const QosProfile& TopicQosProfile(const TransportParams& t, std::string_view topic) {
  for (const TopicQos& o : t.topic_qos) {
    if (o.topic == topic) return o.qos;
  }
  TopicGroup g = TopicGroup::kLogger;
  QosTopicGroup(topic, &g);
  switch (g) {
    case TopicGroup::kObservations:
      return t.observation;
    case TopicGroup::kActions:
      return t.action;
    case TopicGroup::kRolloutControl:
      return t.rollout;
    case TopicGroup::kTeam:
      return t.team;
    case TopicGroup::kLogger:
      break;
  }
  return t.logger;
}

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

std::vector<std::string> QosProfileNames() { return Names(QosTable().profiles); }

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

TransportParams ResolveTransport(const Checker& c, const std::filesystem::path& base_dir) {
  TransportParams t;
  ResolveCyclone(c, &t);
  const std::vector<QosProfile> profiles = RunProfiles(c, base_dir);
  for (const QosProfile& q : profiles) {
    const auto shipped = std::find_if(QosTable().profiles.begin(), QosTable().profiles.end(),
                                      [&](const QosProfile& s) { return s.name == q.name; });
    if (shipped == QosTable().profiles.end() || !(*shipped == q)) t.user_profiles.push_back(q);
  }
  const std::vector<std::string> names = Names(profiles);
  const auto pick = [&](std::string_view field, const QosProfile& fallback) {
    if (!c.Has(field)) return fallback;
    return Named(profiles, c.OneOf(field, names));
  };
  t.world = Named(profiles, c.OneOf("world_qos", names));
  t.team = Named(profiles, c.OneOf("team_qos", names));
  t.logger = Named(profiles, c.OneOf("logger_qos", names));
  t.observation = pick("observation_qos", t.world);
  t.action = pick("action_qos", t.world);
  t.rollout = pick("rollout_qos", t.team);
  const std::vector<std::string> topics = QosTopicNames();
  for (int i = 0; i < c.Size("topic_qos"); ++i) {
    const Checker e = c.Child("topic_qos", i);
    const std::string topic = e.String("topic");
    if (IsControlTopic(topic)) {
      e.Fail("topic", "'" + topic +
                          "' is a control-plane topic with a fixed QoS (reliable, "
                          "transient-local, the run's liveliness lease); allowed: " +
                          internal::JoinNames(topics));
    }
    TopicQos o{e.OneOf("topic", topics), Named(profiles, e.OneOf("profile", names))};
    for (const TopicQos& other : t.topic_qos) {
      if (other.topic == o.topic) e.Fail("topic", "'" + o.topic + "' is given twice");
    }
    t.topic_qos.push_back(std::move(o));
  }
  CheckReliable(t, c);
  t.action_timeout_ms = c.Real("action_timeout_ms", R::Closed(0.0, 60000.0));
  t.resend_ms = c.Real("resend_ms", R::Closed(0.0, 60000.0));
  CheckWorldTimeouts(t, c);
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
  // the per-topic fields only where they differ from the defaults, so that an experiment without
  // them prints (and hashes) as before
  if (t.observation.name != t.world.name) p.set_observation_qos(t.observation.name);
  if (t.action.name != t.world.name) p.set_action_qos(t.action.name);
  if (t.rollout.name != t.team.name) p.set_rollout_qos(t.rollout.name);
  for (const TopicQos& o : t.topic_qos) {
    schema::TopicQosProto* e = p.add_topic_qos();
    e->set_topic(o.topic);
    e->set_profile(o.qos.name);
  }
  for (const QosProfile& q : t.user_profiles) *p.add_qos_profile() = QosToProto(q);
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
