#pragma once

#include <array>
#include <memory>

#include "common/config/experiment.h"
#include "common/nn/policy.h"
#include "common/runtime/in_memory_bus.h"
#include "coordinator/coordinator.h"
#include "robot_agent/robot_agent.h"
#include "sim_server/sim_server.h"

namespace dcada::runtime {

/// The three kinds of machines of one experiment wired to an in-memory bus: one simulator
/// server, four robot agents (each with its own copy of the policy) and one coordinator. Owns
/// them all; nothing is shared between them but the messages.
class InProcessRun {
 public:
  /// Throws std::invalid_argument when the policy's input size is not the environment's.
  InProcessRun(const config::Experiment& experiment, const nn::Policy& policy);
  InProcessRun(const InProcessRun&) = delete;
  InProcessRun& operator=(const InProcessRun&) = delete;

  /// Starts the run and delivers every message; throws std::runtime_error when the machines
  /// stop talking before the coordinator has finished.
  void Run();
  /// Throws the stall error when the bus is idle but the run has not finished.
  void CheckFinished() const;

  simserver::SimServer& sim() { return *sim_; }
  robot::RobotAgent& robot(int i) { return *robots_[static_cast<std::size_t>(i)]; }
  coord::Coordinator& coordinator() { return *coordinator_; }
  InMemoryBus& bus() { return *bus_; }
  const simserver::SimServer& sim() const { return *sim_; }
  const robot::RobotAgent& robot(int i) const { return *robots_[static_cast<std::size_t>(i)]; }
  const coord::Coordinator& coordinator() const { return *coordinator_; }
  const InMemoryBus& bus() const { return *bus_; }

 private:
  std::unique_ptr<simserver::SimServer> sim_;
  std::array<std::unique_ptr<robot::RobotAgent>, protocol::kNumRobots> robots_;
  std::unique_ptr<coord::Coordinator> coordinator_;
  std::unique_ptr<InMemoryBus> bus_;
};

}  // namespace dcada::runtime
