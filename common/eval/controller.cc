#include "common/eval/controller.h"

namespace dcada::eval {

PolicyController::PolicyController(const nn::Policy& policy)
    : policy_(policy),
      transforms_{nn::Transform(policy.arch().obs_dim), nn::Transform(policy.arch().obs_dim),
                  nn::Transform(policy.arch().obs_dim), nn::Transform(policy.arch().obs_dim)},
      scratch_(policy.arch().obs_dim) {}

void PolicyController::Act(int robot, const float* obs, float* action) {
  transforms_[static_cast<std::size_t>(robot)].Apply(obs, scratch_.data());
  policy_.Act(scratch_.data(), action);
}

}  // namespace dcada::eval
