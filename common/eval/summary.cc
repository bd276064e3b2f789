#include "common/eval/summary.h"

#include <cmath>

#include "common/core/rng.h"

namespace dcada::eval {

MeanStd ComputeMeanStd(const std::vector<double>& v) {
  MeanStd s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x / static_cast<double>(v.size());
  if (v.size() > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(v.size() - 1));
  }
  return s;
}

EpisodeSummary Summarize(const std::vector<EpisodeRecord>& records) {
  EpisodeSummary s;
  s.episodes = static_cast<int>(records.size());
  std::vector<double> rewards, progress;
  double successes = 0.0;
  for (const auto& r : records) {
    rewards.push_back(r.reward);
    progress.push_back(r.progress);
    successes += r.success ? 1.0 : 0.0;
    s.total_steps += r.steps;
  }
  s.reward = ComputeMeanStd(rewards);
  s.progress = ComputeMeanStd(progress);
  if (!records.empty()) {
    s.success_rate = successes / static_cast<double>(records.size());
    s.mean_steps = static_cast<double>(s.total_steps) / static_cast<double>(records.size());
  }
  return s;
}

std::vector<EpisodeRecord> RunEpisodes(const sim::World& world, Controller& controller,
                                       std::uint64_t seed, int episodes) {
  std::vector<EpisodeRecord> records;
  sim::WorldState state;
  for (int e = 0; e < episodes; ++e) {
    const auto index = static_cast<std::uint64_t>(e);
    EpisodeRecord rec = RunEpisode(world, core::EpisodeSeed(seed, index), controller, &state);
    rec.episode = index;
    records.push_back(std::move(rec));
  }
  return records;
}

}  // namespace dcada::eval
