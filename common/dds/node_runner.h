#pragma once
// The one thread of a node: a Cyclone waitset holding the read conditions of the node's readers,
// the status conditions of the readers and writers whose matching it waits for, and a guard
// condition for stop (SIGINT/SIGTERM through StopSignal, or Stop). The thread that calls Wait
// runs every reader's callback itself, so it is the only thread that touches the node's state
// machine and writers: no lock, no listener, no polling.

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/dds/dds_support.h"
#include "common/dds/sample_reader.h"

namespace dcada::dds {

class NodeRunner {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Wake : std::uint8_t {
    kEvent,    ///< samples were handed over or a matched status changed
    kTimeout,  ///< the deadline passed first
    kStopped,  ///< Stop() or a stop signal (it stays stopped)
    kFailed,   ///< a reader's callback threw: failure() says what
  };

  explicit NodeRunner(dds_entity_t participant);
  ~NodeRunner();
  NodeRunner(const NodeRunner&) = delete;
  NodeRunner& operator=(const NodeRunner&) = delete;

  /// Wait takes the reader's samples (SampleReader::TakeAll) whenever it holds some.
  void Add(SampleReader* reader);
  /// Wait returns when the publication (writers) or subscription (readers) matched status of
  /// the entity changes, until UnwatchMatches.
  void WatchPublicationMatched(dds_entity_t writer);
  void WatchSubscriptionMatched(dds_entity_t reader);
  /// Wait returns when the liveliness of a writer the reader matches changes.
  void WatchLiveliness(dds_entity_t reader);
  void UnwatchMatches();

  /// Blocks until something is attached triggers or `deadline` passes (Clock::time_point::max():
  /// no deadline), then takes every triggered reader's samples in the order they were added.
  /// A callback's exception ends the wake-up (kFailed): the rest of that reader's batch is
  /// dropped with it, the readers not reached yet keep their samples for the next Wait.
  Wake Wait(Clock::time_point deadline);
  /// The message of the last callback exception.
  const std::string& failure() const { return failure_; }
  /// Samples handed over by the last Wait.
  std::size_t taken() const { return taken_; }
  /// Whether a watched status (matched, liveliness) triggered in the last Wait.
  bool matches_changed() const { return matches_changed_; }

  /// Makes every Wait from now on return kStopped (any thread).
  void Stop();
  bool stopped() const;

 private:
  struct Entry {
    SampleReader* reader = nullptr;  ///< a read condition, else a status condition
    dds_entity_t entity = 0;
    std::uint32_t mask = 0;
    bool attached = false;
  };
  void Watch(dds_entity_t entity, std::uint32_t mask);
  void Attach(std::size_t index);

  Entity waitset_;
  Entity stop_;
  std::vector<Entry> entries_;
  std::vector<dds_attach_t> triggered_;
  std::vector<std::size_t> ready_;
  std::size_t taken_ = 0;
  bool matches_changed_ = false;
  std::string failure_;
};

/// `deadline` as the absolute time of dds_waitset_wait_until (Cyclone's wall clock): DDS_NEVER
/// for Clock::time_point::max(), now for a deadline that has passed.
dds_time_t DdsDeadline(NodeRunner::Clock::time_point deadline);

}  // namespace dcada::dds
