#include "common/sim/stress.h"

#include <algorithm>

namespace dcada::sim {

void ResetDelay(const StressParams& stress, const float* first_obs, int dim, DelayLine* line) {
  const auto slots = static_cast<std::size_t>(stress.delay_steps + 1);
  const auto d = static_cast<std::size_t>(dim);
  line->buffer.resize(slots * d);
  for (std::size_t k = 0; k < slots; ++k)
    std::copy(first_obs, first_obs + dim, &line->buffer[k * d]);
  line->head = 0;
}

void ApplyStress(const StressParams& stress, const float* clean, int dim, DelayLine* line,
                 core::Rng& rng, float* out) {
  const auto d = static_cast<std::size_t>(dim);
  // delay: push the new observation, read the oldest slot
  if (stress.delay_steps > 0) {
    const int slots = stress.delay_steps + 1;
    line->head = (line->head + 1) % slots;
    std::copy(clean, clean + dim, &line->buffer[static_cast<std::size_t>(line->head) * d]);
    const int oldest = (line->head + 1) % slots;
    std::copy_n(&line->buffer[static_cast<std::size_t>(oldest) * d], dim, out);
  } else {
    std::copy(clean, clean + dim, out);
  }
  if (stress.noise_std > 0.0) {
    for (std::size_t k = 0; k < d; ++k) {
      out[k] = static_cast<float>(out[k] + stress.noise_std * rng.Normal());
    }
  }
  if (stress.dropout_prob > 0.0) {
    for (std::size_t k = 0; k < d; ++k) {
      if (rng.Uniform() < stress.dropout_prob) out[k] = 0.0F;
    }
  }
}

}  // namespace dcada::sim
