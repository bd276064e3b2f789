#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "common/eval/controller.h"
#include "common/sim/world.h"

namespace dcada::eval {

/// The outcome of one episode, as logged per line by `dcada rollout`.
struct EpisodeRecord {
  std::uint64_t episode = 0;
  std::uint64_t seed = 0;
  double reward = 0.0;  ///< undiscounted team return
  bool success = false;
  double progress = 0.0;
  int steps = 0;
  std::vector<std::pair<std::string, double>> counters;
};

/// Runs one episode of `world` from `seed` with `controller` until it ends or `max_steps`
/// joint steps have run (max_steps <= 0: the horizon).
EpisodeRecord RunEpisode(const sim::World& world, std::uint64_t seed, Controller& controller,
                         sim::WorldState* state, int max_steps = 0);

}  // namespace dcada::eval
