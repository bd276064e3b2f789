#pragma once
// test helpers: summary.json files of a small synthetic sweep, as RunExperiment writes them

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/sweep/plan.h"

namespace dcada::sweep::test {

// one run's numbers
struct Fake {
  RunSpec spec;
  double reward = 0.0;
  double success = 0.0;
  std::vector<double> metric;
  double wall = 1.0;
  std::uint64_t episodes = 4;
};

// a summary.json as RunExperiment writes it, with the fields the report reads
inline std::string SummaryText(const Fake& f) {
  nlohmann::ordered_json j;
  j["schema"] = "dcada.run_summary.v1";
  j["env"] = f.spec.env;
  j["level"] = f.spec.level;
  j["method"] = f.spec.method;
  j["ablation"] = f.spec.ablation;
  j["stress"] = f.spec.stress;
  j["seed"] = f.spec.seed;
  j["budget"] = 1000;
  j["steps_used"] = 1000;
  j["episodes"] = f.episodes;
  j["mean_reward"] = f.reward;
  j["success_rate"] = f.success;
  j["mean_progress"] = f.success / 2.0;
  // dcada: 36 evaluation rollouts beside its nominal episodes, 288 bytes of broadcast returns
  const std::uint64_t rollouts = f.episodes + (f.spec.method == "dcada" ? 36 : 0);
  j["rollouts"] = rollouts;
  j["scalar_feedback_bytes"] = f.spec.method == "dcada" ? 288 : 0;
  j["published_feedback_bytes"] = 8 * rollouts;
  j["accepted_updates"] = {1, 0, 2, 0};
  j["task_metric"] = {{"name", f.spec.env == "mapping" ? "coverage" : "delivered"},
                      {"values", f.metric}};
  j["wall_seconds"] = f.wall;
  j["steps_per_second"] = 1000.0 / f.wall;
  return j.dump(2);
}

inline void WriteRun(const std::filesystem::path& root, const Fake& f) {
  const auto dir = root / f.spec.RelativeDir();
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "summary.json") << SummaryText(f);
}

inline std::string ReadFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// mapping and warehouse, dcada and shared at H0 and H3, seeds 0-2; dcada m4 and shared under
// noise at mapping H3
inline void WriteSyntheticSweep(const std::filesystem::path& root) {
  for (const char* env : {"mapping", "warehouse"}) {
    for (const char* level : {"H0", "H3"}) {
      for (std::uint64_t seed = 0; seed < 3; ++seed) {
        const auto s = static_cast<double>(seed);
        const std::vector<double> metric = std::string(env) == "mapping"
                                               ? std::vector<double>{0.4, 0.6, 0.8, 0.95}
                                               : std::vector<double>{0, 1, 2, 3};
        WriteRun(root,
                 {{env, level, "dcada", "none", "clean", seed}, 10.0 + s, 0.5, metric, 1.0 + s});
        WriteRun(root, {{env, level, "shared", "none", "clean", seed},
                        8.0 + 2.0 * s,
                        0.25,
                        {0, 0, 1, 1},
                        2.0});
      }
    }
  }
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const auto s = static_cast<double>(seed);
    WriteRun(root, {{"mapping", "H3", "dcada", "m4", "clean", seed}, 9.0 + s, 0.5, {0.5}, 1.0});
    WriteRun(root, {{"mapping", "H3", "shared", "none", "noise", seed}, 1.0, 0.0, {0.1}, 1.0});
  }
}

}  // namespace dcada::sweep::test
