#pragma once

#include <array>
#include <memory>

#include "common/nn/policy.h"
#include "common/nn/transform.h"
#include "common/sim/params.h"

namespace dcada::eval {

/// Maps each robot's observation to its action. Implementations are deterministic.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void Act(int robot, const float* obs, float* action) = 0;
};

/// a_i = pi(g_phi_i(o_i)): one frozen policy, one transform per robot.
class PolicyController final : public Controller {
 public:
  /// The policy must outlive the controller; transforms start at zero (the identity).
  explicit PolicyController(const nn::Policy& policy);
  void Act(int robot, const float* obs, float* action) override;
  nn::Transform& transform(int robot) { return transforms_[static_cast<std::size_t>(robot)]; }

 private:
  const nn::Policy& policy_;
  std::array<nn::Transform, sim::kNumRobots> transforms_;
  Eigen::VectorXf scratch_;
};

/// Always outputs the zero action (a reference point for measurements).
class ZeroController final : public Controller {
 public:
  void Act(int /*robot*/, const float* /*obs*/, float* action) override {
    action[0] = 0.0F;
    action[1] = 0.0F;
  }
};

}  // namespace dcada::eval
