#include "common/runtime/in_process_run.h"

#include <stdexcept>
#include <string>

namespace dcada::runtime {

InProcessRun::InProcessRun(const config::Experiment& experiment, const nn::Policy& policy) {
  sim_ =
      std::make_unique<simserver::SimServer>(experiment.env, experiment.sensors, experiment.stress);
  if (policy.arch().obs_dim != sim_->world().obs_dim()) {
    std::string msg = "policy input size ";
    msg.append(std::to_string(policy.arch().obs_dim))
        .append(" does not match the environment's observation size ")
        .append(std::to_string(sim_->world().obs_dim()));
    throw std::invalid_argument(msg);
  }
  std::array<robot::RobotAgent*, protocol::kNumRobots> robots{};
  for (int i = 0; i < protocol::kNumRobots; ++i) {
    robot::RobotConfig rc;
    rc.robot = i;
    rc.run_seed = experiment.seed;
    rc.method = experiment.method;
    auto& slot = robots_[static_cast<std::size_t>(i)];
    slot = std::make_unique<robot::RobotAgent>(rc, policy);
    robots[static_cast<std::size_t>(i)] = slot.get();
  }
  coordinator_ = std::make_unique<coord::Coordinator>(coord::CoordinatorConfig::From(experiment));
  bus_ = std::make_unique<InMemoryBus>(sim_.get(), robots, coordinator_.get());
}

void InProcessRun::Run() {
  bus_->Start();
  bus_->RunUntilIdle();
  CheckFinished();
}

void InProcessRun::CheckFinished() const {
  if (coordinator_->finished()) return;
  std::string msg = "run stalled after ";
  msg.append(std::to_string(coordinator_->log().steps_used))
      .append(" steps: the coordinator is waiting for a report (dropped messages: simulator ")
      .append(std::to_string(sim_->stats().dropped()))
      .append(", coordinator ")
      .append(std::to_string(coordinator_->stats().dropped()))
      .append(")");
  throw std::runtime_error(msg);
}

}  // namespace dcada::runtime
