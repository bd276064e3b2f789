#pragma once

#include "common/core/rng.h"
#include "common/sim/params.h"
#include "common/sim/world_state.h"

namespace dcada::sim {

/// Fills the delay line of one robot with its first observation (episode start).
void ResetDelay(const StressParams& stress, const float* first_obs, int dim, DelayLine* line);

/// Applies the stress condition to one robot's freshly sensed observation `clean` (length dim)
/// and writes what the robot sees to `out`: the observation from `delay_steps` earlier
/// (the first one while the episode is younger), then Gaussian noise, then feature dropout.
void ApplyStress(const StressParams& stress, const float* clean, int dim, DelayLine* line,
                 core::Rng& rng, float* out);

}  // namespace dcada::sim
