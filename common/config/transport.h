#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dcada::config {

enum class Reliability { kReliable, kBestEffort };
enum class Durability { kVolatile, kTransientLocal };

/// A named QoS profile of configs/transport/qos.pbtxt, applied to every writer and reader of a
/// channel.
struct QosProfile {
  std::string name;
  Reliability reliability = Reliability::kReliable;
  int history_depth = 10;  ///< keep-last depth; 0 means keep-all
  Durability durability = Durability::kVolatile;
  double deadline_ms = 0;          ///< 0: none
  double liveliness_lease_ms = 0;  ///< automatic liveliness; 0: infinite
  double latency_budget_ms = 0;
  double max_blocking_ms = 1000;
  bool operator==(const QosProfile&) const = default;
};

/// The QoS groups of a run's topics (docs/DISTRIBUTED.md §QoS per topic). The control plane
/// (dcada_log_status_*, dcada_log_control) is in none: it keeps its fixed control QoS.
enum class TopicGroup { kObservations, kActions, kRolloutControl, kTeam, kLogger };

/// One topic's own profile, overriding its group's.
struct TopicQos {
  std::string topic;
  QosProfile qos;
  bool operator==(const TopicQos&) const = default;
};

/// The DDS QoS events of one topic's readers and writers, as Cyclone counts them (cumulative
/// total counts; docs/DISTRIBUTED.md §QoS events): proc/<name>.json per process, summary.json
/// summed over the processes.
struct QosEvents {
  std::uint64_t offered_deadline_missed = 0;     ///< writers
  std::uint64_t requested_deadline_missed = 0;   ///< readers
  std::uint64_t liveliness_lost = 0;             ///< writers
  std::uint64_t liveliness_not_alive = 0;        ///< readers: times a writer became not alive
  std::uint64_t offered_incompatible_qos = 0;    ///< writers
  std::uint64_t requested_incompatible_qos = 0;  ///< readers
  int last_policy_id = 0;  ///< of the last incompatible QoS (DDS_*_QOS_POLICY_ID); 0: none
  void Add(const QosEvents& o);
  bool Any() const;
  /// The counts with their names in the result files, in this order (last_policy_id last).
  std::vector<std::pair<std::string_view, std::int64_t>> Named() const;
  bool operator==(const QosEvents&) const = default;
};

/// What the simulator applies for a robot whose action did not arrive in time.
enum class Fallback { kZero, kHold };

/// The `transport` section of an experiment: used by the distributed runtime only.
struct TransportParams {
  /// The Cyclone DDS configuration: a shipped profile's name (configs/transport/<name>.xml),
  /// the path of a user's Cyclone XML file (ending in .xml), or "env": the CYCLONEDDS_URI of
  /// each process's environment (docs/DISTRIBUTED.md §Transport configuration)
  std::string profile;
  /// the network interface (name or address) to use; empty: the profile's
  std::string interface;
  std::vector<std::string> peers;  ///< unicast discovery peers added to the profile's
  std::string multicast;           ///< "on", "off" or empty: the profile's
  /// Cyclone's MaxMessageSize in bytes; 0: the profile's, or for a chosen interface its MTU less
  /// the IPv4 and UDP headers, so that no datagram is IP-fragmented
  int max_message_size = 0;
  QosProfile world, team, logger;
  /// the groups' profiles: observations and actions default to world, rollout control to team
  QosProfile observation, action, rollout;
  std::vector<TopicQos> topic_qos;  ///< per-topic overrides, in config order
  /// the profiles of qos_file and the inline ones that are not shipped ones (new names, or a
  /// shipped name with other values), in order: the resolved experiment records them inline
  std::vector<QosProfile> user_profiles;
  double action_timeout_ms = 0;  ///< 0: wait for every action (up to robot_timeout_s)
  /// the simulator sends a step's observations again to the robots whose actions are this
  /// late, and every resent observation is answered again (a lost sample on a best-effort world
  /// channel costs this, not a fallback); 0: never (docs/WIRE.md §Loss)
  double resend_ms = 0;
  Fallback fallback = Fallback::kHold;
  double robot_timeout_s = 10;
  double discovery_timeout_s = 20;
  double stall_timeout_s = 30;
  /// The DDS liveliness lease of every process's status writer and of the coordinator's
  /// run-control writer: a process that shows no sign of life for this long (stopped, hung, cut
  /// off) is reported at once, naming it.
  double liveliness_lease_s = 1;
  /// A process lost for this much longer fails the run, naming it (a process that is merely
  /// slow comes back before).
  double hang_timeout_s = 8;
  /// dcada launch restarts the run from its newest checkpoint after a process dies by a signal,
  /// at most this many times per process (docs/FAULTS.md §Restart)
  int restarts_per_process = 3;
  bool operator==(const TransportParams&) const = default;
};

/// The transport profile that takes the Cyclone DDS configuration from each process's
/// CYCLONEDDS_URI.
inline constexpr std::string_view kEnvProfile = "env";
/// True for a profile that names a user's Cyclone DDS XML file (ends in .xml).
bool IsTransportFile(std::string_view profile);
/// True for a shipped profile that pins its network interface (the loopback ones).
bool ProfilePinsInterface(std::string_view profile);

/// Names of the shipped Cyclone DDS profiles (configs/transport/*.xml), sorted.
std::vector<std::string> TransportProfileNames();
/// The XML text of a profile; throws ConfigError naming the allowed profiles when unknown.
std::string_view TransportProfileXml(std::string_view name);
/// Names of the QoS profiles in the order of configs/transport/qos.pbtxt.
std::vector<std::string> QosProfileNames();
/// A QoS profile; throws ConfigError naming the allowed profiles when unknown.
QosProfile LoadQosProfile(std::string_view name);
std::string_view FallbackName(Fallback fallback);

/// The topics whose QoS a config can set (every topic of a run but the control plane's), in
/// the order of the groups.
std::vector<std::string> QosTopicNames();
/// The group of a topic of QosTopicNames; false for any other name.
bool QosTopicGroup(std::string_view topic, TopicGroup* group);
std::string_view TopicGroupName(TopicGroup group);
/// The QoS a topic of QosTopicNames gets: its own override, else its group's profile.
const QosProfile& TopicQosProfile(const TransportParams& t, std::string_view topic);

}  // namespace dcada::config
