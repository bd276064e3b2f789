#pragma once
// internal: what the three nodes share: the participant and QoS of the run, the node's lock and
// failure state, its ProcessStatus writer and (for the simulator and robots) the RunControl
// reader that ends the run.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common/dds/dds_support.h"
#include "common/dds/node.h"
#include "dcada.h"

namespace dcada::dds::internal {

using Clock = std::chrono::steady_clock;

inline constexpr std::uint8_t kStateReady = 0;
inline constexpr std::uint8_t kStateFinal = 1;
inline constexpr std::uint8_t kStateFailed = 2;
inline constexpr std::uint8_t kControlEnd = 1;
inline constexpr std::uint8_t kControlAbort = 2;

/// "simulator", "robot 2", "coordinator"
std::string NodeName(Role role, int robot);

class NodeBase {
 protected:
  NodeBase(const NodeOptions& options, Role role);
  ~NodeBase();
  NodeBase(const NodeBase&) = delete;
  NodeBase& operator=(const NodeBase&) = delete;

  /// Runs f under the node's lock (from a listener); an exception fails the node.
  void Guard(const std::function<void()>& f);
  /// The same with the lock already held (the main loop).
  void GuardLocked(const std::function<void()>& f);
  /// Records the first failure and wakes the main loop (lock held).
  void FailLocked(const std::string& message);
  /// Publishes this node's ProcessStatus with counters_ (lock held or not running listeners).
  void PublishStatus(std::uint8_t state);
  /// Subscribes to RunControl: kControlEnd sets ended_, kControlAbort fails the node.
  void ListenForControl();
  /// Waits for the peers of this node (ready() polled) within the discovery timeout; throws
  /// with describe() appended when they do not appear.
  void WaitForPeers(const std::function<bool()>& ready,
                    const std::function<std::string()>& describe);
  /// After the run: final status, acknowledged before the participant goes.
  void Finish();
  /// On a failure: tells the others (status "failed"), then throws the error.
  [[noreturn]] void Abort();

  /// A writer whose samples, bytes and retransmits end up in counters_.topics.
  std::unique_ptr<Writer> MakeWriter(dds_entity_t topic, const dds_topic_descriptor_t* desc,
                                     const dds_qos_t* qos);

  std::unique_ptr<Reader> MakeReader(dds_entity_t topic, const dds_qos_t* qos,
                                     Reader::Callback cb) {
    return std::make_unique<Reader>(participant_.get(), topic, qos, std::move(cb));
  }

  const NodeOptions& options_;
  const config::TransportParams& transport_;
  Role role_;
  std::string name_;
  Participant participant_;
  QosPtr world_qos_, team_qos_, logger_qos_, control_qos_;
  dds_entity_t status_topic_ = 0;
  dds_entity_t control_topic_ = 0;
  std::unique_ptr<Writer> status_writer_;
  std::unique_ptr<Reader> control_reader_;

  std::mutex mu_;
  std::condition_variable cv_;
  std::string error_;
  bool ended_ = false;
  Clock::time_point last_message_ = Clock::now();
  NodeCounters counters_;

 private:
  /// Fills counters_.topics from every writer made by MakeWriter.
  void CollectWriterStats();
  std::vector<const Writer*> writers_;
};

}  // namespace dcada::dds::internal
