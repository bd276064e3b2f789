#pragma once

#include <cstdint>
#include <vector>

#include "common/eval/episode.h"

namespace dcada::eval {

struct MeanStd {
  double mean = 0.0;
  double std = 0.0;  ///< sample standard deviation (n - 1)
};
MeanStd ComputeMeanStd(const std::vector<double>& values);

/// Aggregates of a set of episodes.
struct EpisodeSummary {
  int episodes = 0;
  MeanStd reward;
  MeanStd progress;
  double success_rate = 0.0;
  double mean_steps = 0.0;
  std::int64_t total_steps = 0;
};
EpisodeSummary Summarize(const std::vector<EpisodeRecord>& records);

/// Runs `episodes` episodes with seeds EpisodeSeed(seed, k) and returns their records.
std::vector<EpisodeRecord> RunEpisodes(const sim::World& world, Controller& controller,
                                       std::uint64_t seed, int episodes);

}  // namespace dcada::eval
