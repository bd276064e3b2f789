#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "common/eval/summary.h"
#include "common/nn/policy.h"
#include "common/sim/world.h"
#include "common/train/a2c_trainer.h"

namespace dcada::train {

/// When and how the deterministic policy is validated during pretraining.
struct SelectionConfig {
  std::int64_t steps = 0;                ///< joint environment steps of the whole training
  std::int64_t eval_every = 0;           ///< steps between validations (0: only at the end)
  int validation_episodes = 16;          ///< episodes per validation
  std::uint64_t validation_seed = 2000;  ///< run seed of the validation episodes
};

/// The policy kept by model selection.
struct SelectedPolicy {
  nn::Policy policy;
  eval::EpisodeSummary validation;  ///< its validation episodes
  std::int64_t steps = 0;           ///< the training steps at which it was validated
};

/// Called after each validation: the steps so far, its summary, and whether it is the best yet.
using ValidationCallback =
    std::function<void(std::int64_t steps, const eval::EpisodeSummary& v, bool best)>;

/// Trains for config.steps joint steps; every eval_every steps and once at the end the
/// deterministic policy plays validation episodes (seed validation_seed, disjoint from a final
/// evaluation's) on `world`, and the best one by mean progress, then mean reward, is returned.
/// on_update sees every update (after that update's validation, if any), on_validation every
/// validation (either may be empty).
SelectedPolicy TrainWithModelSelection(A2cTrainer* trainer, const sim::World& world,
                                       const SelectionConfig& config,
                                       const std::function<void(const UpdateStats&)>& on_update,
                                       const ValidationCallback& on_validation);

}  // namespace dcada::train
