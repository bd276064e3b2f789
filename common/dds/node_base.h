#pragma once
// internal: what the three nodes share: the participant and QoS of the run, the node's one
// thread (a NodeRunner: every reader's callback runs on the thread that waits), its failure
// state, its ProcessStatus writer and (for the simulator and robots) the RunControl reader that
// ends the run.

#include <chrono>
#include <functional>
#include <memory>
#include <string>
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
inline constexpr std::uint8_t kControlEnd = 1;
inline constexpr std::uint8_t kControlAbort = 2;

/// "simulator", "robot 2", "coordinator"
std::string NodeName(Role role, int robot);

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
  /// Waits for the peers of this node (ready() checked at each matched-status change and
  /// sample) within the discovery timeout; throws with describe() appended when they do not
  /// appear.
  void WaitForPeers(const std::function<bool()>& ready,
                    const std::function<std::string()>& describe);
  /// After the run: final status, acknowledged before the participant goes.
  void Finish();
  /// On a failure: tells the others (status "failed"), then throws the error.
  [[noreturn]] void Abort();

  /// A writer whose samples, bytes and retransmits end up in counters_.topics.
  std::unique_ptr<Writer> MakeWriter(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                     const dds_qos_t* qos);
  /// A reader whose callback runs in Wait, on the node's thread.
  std::unique_ptr<SampleReader> MakeReader(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                           const dds_qos_t* qos, SampleReader::Callback cb);

  const NodeOptions& options_;
  const config::TransportParams& transport_;
  Role role_;
  std::string name_;
  Participant participant_;
  NodeRunner runner_;
  QosPtr world_qos_, team_qos_, logger_qos_, control_qos_;
  dds_entity_t status_topic_ = 0;
  dds_entity_t control_topic_ = 0;
  std::unique_ptr<Writer> status_writer_;
  std::unique_ptr<SampleReader> control_reader_;

  std::string error_;
  bool ended_ = false;
  Clock::time_point last_message_ = Clock::now();
  NodeCounters counters_;

 private:
  /// Fills counters_.topics from every writer made by MakeWriter.
  void CollectWriterStats();
  std::vector<const Writer*> writers_;
  std::vector<const SampleReader*> readers_;
};

}  // namespace dcada::dds::internal
