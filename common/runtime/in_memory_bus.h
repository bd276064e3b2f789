#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>

#include "common/protocol/messages.h"
#include "coordinator/coordinator.h"
#include "robot_agent/robot_agent.h"
#include "sim_server/sim_server.h"

namespace dcada::runtime {

/// Messages delivered per channel (a team message counts once, however many robots get it).
struct BusStats {
  std::uint64_t world_messages = 0;
  std::uint64_t team_messages = 0;
  std::uint64_t logger_messages = 0;
  std::uint64_t undeliverable = 0;  ///< an observation addressed to no robot
};

/// Connects the simulator server, the four robot agents and the coordinator in one process:
/// one FIFO queue, delivered in order, one message at a time. Routing follows the topics:
/// RolloutStart and Action to the simulator, Observation to its robot only, team messages to
/// every robot (in robot order), RolloutReport to the coordinator. Buffers are reused, so a
/// step allocates nothing once they have grown, and a machine writes its messages straight
/// into the queue (nothing is copied).
class InMemoryBus {
 public:
  /// The machines must outlive the bus.
  InMemoryBus(simserver::SimServer* sim,
              std::array<robot::RobotAgent*, protocol::kNumRobots> robots,
              coord::Coordinator* coordinator);

  /// Lets the coordinator begin the run (its first messages are queued).
  void Start();
  /// Queues a message as if a machine had sent it (tests, fault injection).
  void Post(const protocol::Message& message);
  /// Delivers the oldest queued message; false when the queue is empty.
  bool DeliverOne();
  /// Delivers until the queue is empty; returns the number of messages delivered.
  std::uint64_t RunUntilIdle();

  /// The next message to be delivered, or nullptr.
  const protocol::Message* Peek() const;
  std::size_t pending() const { return current_.size() - head_ + next_.size(); }
  const BusStats& stats() const { return stats_; }

  /// Called with every message just before it is delivered (tests and tracing); it must not
  /// post messages.
  void set_observer(std::function<void(const protocol::Message&)> observer) {
    observer_ = std::move(observer);
  }

 private:
  void Dispatch(const protocol::Message& message);

  simserver::SimServer* sim_;
  std::array<robot::RobotAgent*, protocol::kNumRobots> robots_;
  coord::Coordinator* coordinator_;
  protocol::Outbox current_;  // the round being delivered, from head_ on
  std::size_t head_ = 0;
  protocol::Outbox next_;  // what the machines send meanwhile: the next round
  std::function<void(const protocol::Message&)> observer_;
  BusStats stats_;
};

}  // namespace dcada::runtime
