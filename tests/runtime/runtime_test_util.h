#pragma once
// helpers of the runtime tests: small experiments and a seeded random-init policy

#include <cstdint>
#include <optional>
#include <string>

#include "common/config/experiment.h"
#include "common/core/rng.h"
#include "common/nn/mlp.h"
#include "common/nn/policy.h"
#include "common/sim/params.h"

namespace dcada::runtime::test {

// a resolved experiment with a short horizon (Tc = horizon / 4 for dcada and local_ft)
inline config::Experiment SmallExperiment(const std::string& env, const std::string& method,
                                          const std::string& ablation, std::uint64_t budget,
                                          int horizon = 100, std::uint64_t seed = 0) {
  config::Overrides o;
  o.env = env;
  o.level = "H3";
  o.method = method;
  o.ablation = ablation;
  o.budget = budget;
  o.seed = seed;
  config::Experiment e = config::LoadExperiment(std::nullopt, o);
  e.env.common.horizon = horizon;
  return e;
}

// a seeded random-init policy of the environment with full-scale heads, so that the robots move
// and returns differ between candidates (Policy::Random scales the heads by 0.01); hidden 64
// keeps the tests fast
inline nn::Policy TestPolicy(const config::Experiment& e, std::uint64_t seed = 1) {
  nn::PolicyArch arch;
  arch.obs_dim = sim::ObsLayout::For(e.env.kind).dim();
  arch.hidden = 64;
  nn::Mlp mlp({arch.obs_dim, arch.hidden, arch.hidden, 2 * arch.action_dim});
  core::Rng rng(seed, core::Stream::kPolicyInit);
  mlp.InitGlorot(rng, 1.0F);
  return mlp.ToPolicy(arch);
}

}  // namespace dcada::runtime::test
