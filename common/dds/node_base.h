#pragma once
// internal: what the three nodes share: the participant and QoS of the run, the node's one
// thread (a NodeRunner: every reader's callback runs on the thread that waits), its failure
// state, its ProcessStatus writer and (for the simulator and robots) the RunControl reader that
// ends the run.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/dds_support.h"
#include "common/dds/node.h"
#include "common/dds/node_runner.h"
#include "common/dds/sample_reader.h"
#include "dcada.h"

namespace dcada::dds::internal {

using Clock = NodeRunner::Clock;

inline constexpr std::uint8_t kStateReady = 0;
inline constexpr std::uint8_t kStateFinal = 1;
inline constexpr std::uint8_t kStateFailed = 2;
inline constexpr std::uint8_t kControlHeartbeat = 0;
inline constexpr std::uint8_t kControlEnd = 1;
inline constexpr std::uint8_t kControlAbort = 2;

/// "simulator", "robot 2", "coordinator"
std::string NodeName(Role role, int robot);
/// The process's file name: "sim_server", "robot2", "coordinator" (protocol/topics.h).
std::string ProcessName(Role role, int robot);

/// The Cyclone DDS configuration of the run's domain for `transport` (domain_config.h), logged
/// with what dcada adds to the profile.
std::string DomainText(const config::TransportParams& transport, const std::string& node,
                       std::uint32_t domain, bool secured);

/// A SHA-256 as 64 lowercase hex digits into 32 bytes (zeros for an empty or invalid text), and
/// back (empty for zeros).
void HexToBytes(std::string_view hex, std::uint8_t (&out)[32]);
std::string BytesToHex(const std::uint8_t (&bytes)[32]);

/// A duration in seconds as the clock's duration.
Clock::duration Seconds(double s);

class NodeBase {
 protected:
  NodeBase(const NodeOptions& options, Role role);
  ~NodeBase();
  NodeBase(const NodeBase&) = delete;
  NodeBase& operator=(const NodeBase&) = delete;

  /// What the node makes of one wake-up of its thread (runner_.Wait: samples arrived and were
  /// handed to the readers' callbacks, a matched status changed, the node was stopped, or the
  /// deadline passed): a stop (SIGINT, SIGTERM) or a callback's exception becomes the node's
  /// failure; samples refresh last_message_.
  void Woke(NodeRunner::Wake wake);
  /// Records the first failure.
  void Fail(const std::string& message);
  /// Publishes this node's ProcessStatus with counters_.
  void PublishStatus(std::uint8_t state);
  /// Subscribes to RunControl: kControlEnd sets ended_, kControlAbort fails the node.
  void ListenForControl();
  /// Waits within the discovery timeout until every reader and writer of this node matches
  /// its peers (and ready(), if given, holds; checked at each matched-status change and
  /// sample); throws naming what is missing (and describe(), if given) when they do not appear.
  /// Then the senders are locked: from here on a writer of the run's topics that was not
  /// matched now, or a reader of an observation topic, fails the run (CheckMatches).
  void WaitForPeers(const std::function<bool()>& ready = {},
                    const std::function<std::string()>& describe = {});
  /// From now on, `who` (e.g. "simulator") shows signs of life through `reader`'s writer: its
  /// loss (no sign for the liveliness lease) is logged at once, naming it; lost for
  /// hang_timeout_s more, it fails the node (CheckLiveliness, from Woke). Only while
  /// watch_liveliness_ is set.
  void WatchLiveliness(const SampleReader* reader, std::string who);
  /// The node's next liveliness event: its next heartbeat, or the time by which a lost process
  /// fails it (Clock::time_point::max(): none, outside the run).
  Clock::time_point LivelinessDeadline() const;
  /// What the node writes as its sign of life, every lease / 3 while watch_liveliness_ (Cyclone
  /// 0.10 marks a writer alive again after a loss only when it writes: a lease alone is not
  /// renewed). Sim and robots: their ProcessStatus; the coordinator: a RunControl heartbeat.
  std::function<void()> heartbeat_;
  /// Fails the node when a reader matches a writer that is not the run's, or an exact writer
  /// (observations) a reader that is not the run's: before the lock, more than the run has;
  /// after it, any that was not there at the lock. Called at each matched-status change.
  void CheckMatches();
  /// After the run: final status, acknowledged before the participant goes.
  void Finish();
  /// On a failure: tells the others (status "failed"), then throws the error.
  [[noreturn]] void Abort();

  /// The QoS of a topic of the run (config::TopicQosProfile: its override, else its group's
  /// profile), made once per topic and owned by the node.
  const dds_qos_t* TopicQos(const std::string& topic);
  /// Reads the liveliness-changed status of a reader of this node, counting its writers'
  /// transitions to not alive into that reader's QoS events (every read goes through here).
  dds_liveliness_changed_status_t LivelinessStatus(dds_entity_t reader);
  /// Fills counters_.qos_events (per topic, every reader and writer of the node) from
  /// Cyclone's cumulative status counts.
  void CollectQosEvents();
  /// Called about once per second before RUN/live/<name>.json is written (dcada top): a
  /// node copies its machine's live counters into counters_ here (cheap ones only).
  std::function<void()> refresh_live_;
  /// The coordinator's progress for the live file (steps_used, budget, episodes, rollouts).
  LiveProgress progress_;

  /// A writer whose samples, bytes and retransmits end up in counters_.topics; the run has
  /// `readers` readers of it (at least; exactly if `exact`: a topic only they may read).
  std::unique_ptr<Writer> MakeWriter(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                     const dds_qos_t* qos, int readers, bool exact = false);
  /// A reader whose callback runs in Wait, on the node's thread; the run has exactly `writers`
  /// writers of its topic.
  std::unique_ptr<SampleReader> MakeReader(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                           const dds_qos_t* qos, int writers,
                                           SampleReader::Callback cb);

  const NodeOptions& options_;
  const config::TransportParams& transport_;
  Role role_;
  std::string name_;
  Participant participant_;
  NodeRunner runner_;
  QosPtr control_qos_;
  dds_entity_t status_topic_ = 0;
  dds_entity_t control_topic_ = 0;
  std::unique_ptr<Writer> status_writer_;
  std::unique_ptr<SampleReader> control_reader_;

  std::string error_;
  bool locked_ = false;            ///< the senders are checked (WaitForPeers has returned)
  bool watch_liveliness_ = false;  ///< the run is on: a lost peer is a failure
  bool ended_ = false;
  Clock::time_point last_message_ = Clock::now();
  NodeCounters counters_;

 private:
  /// Fills counters_.topics from every writer made by MakeWriter.
  void CollectWriterStats();
  /// Writes RUN/live/<name>.json when a second has passed since the last time (or now).
  void MaybeWriteLive(Clock::time_point now, bool force = false);
  std::map<std::string, QosPtr> topic_qos_;
  Clock::time_point next_live_{};
  std::int64_t started_unix_ms_ = 0;
  /// One reader or writer and the peers the run gives it.
  struct Endpoint {
    dds_entity_t entity = 0;
    bool writer = false;
    std::string topic;
    int peers = 0;
    bool exact = true;
    std::vector<dds_instance_handle_t> allowed;  ///< matched at the lock, sorted
    std::uint64_t not_alive = 0;                 ///< readers: writers that became not alive
  };
  struct Liveliness {
    const SampleReader* reader = nullptr;
    std::string who;
    bool seen = false;  ///< alive once
    bool lost = false;
    Clock::time_point lost_at{};
  };
  void CheckLiveliness(Clock::time_point now);
  Clock::time_point next_heartbeat_{};
  std::vector<Liveliness> liveliness_;
  /// The failure message for foreign peers of `e` (`matched` in all).
  std::string ForeignEndpoint(const Endpoint& e, std::size_t matched,
                              const std::vector<dds_instance_handle_t>& foreign) const;
  std::vector<const Writer*> writers_;
  std::vector<SampleReader*> readers_;
  std::vector<Endpoint> endpoints_;
};

}  // namespace dcada::dds::internal
