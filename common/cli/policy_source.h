#pragma once
// The commands' view of policy resolution (common/policy) and the controller of a resolved
// policy for the rollout command.

#include <memory>

#include "common/eval/controller.h"
#include "common/policy/policy_source.h"

namespace dcada::cli {

using policy::DescribePolicy;
using policy::FindCheckpoint;
using policy::PolicyChoice;
using policy::PolicySource;
using policy::ResolvePolicy;

/// A controller for the source: the policy behind identity transforms, or the zero action.
std::unique_ptr<eval::Controller> MakeController(const PolicySource& source);

}  // namespace dcada::cli
