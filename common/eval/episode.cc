#include "common/eval/episode.h"

namespace dcada::eval {

EpisodeRecord RunEpisode(const sim::World& world, std::uint64_t seed, Controller& controller,
                         sim::WorldState* state, int max_steps) {
  if (max_steps <= 0) max_steps = world.horizon();
  world.Reset(seed, state);
  EpisodeRecord rec;
  rec.seed = seed;
  sim::JointAction actions{};
  while (!state->done && state->t < max_steps) {
    for (int i = 0; i < sim::kNumRobots; ++i) {
      controller.Act(i, world.Observation(*state, i), actions[static_cast<std::size_t>(i)].data());
    }
    world.Step(actions, state);
  }
  rec.reward = state->episode_return;
  rec.success = state->success;
  rec.progress = world.Progress(*state);
  rec.steps = state->t;
  for (const auto& [name, value] : world.Counters(*state)) rec.counters.emplace_back(name, value);
  return rec;
}

}  // namespace dcada::eval
