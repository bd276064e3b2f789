#include "common/cli/policy_source.h"

namespace dcada::cli {

std::unique_ptr<eval::Controller> MakeController(const PolicySource& source) {
  if (!source.policy) return std::make_unique<eval::ZeroController>();
  return std::make_unique<eval::PolicyController>(*source.policy);
}

}  // namespace dcada::cli
