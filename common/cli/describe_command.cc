// `dcada describe`: the observation layout, the team's sensor suites and the transform's
// parameter blocks as JSON
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "common/cli/commands.h"
#include "common/cli/subcommand.h"
#include "common/nn/transform.h"
#include "common/sim/params.h"

namespace dcada::cli {
namespace {

struct DescribeOptions {
  ExperimentFlags experiment;
};

int RunDescribe(const DescribeOptions& opts, std::ostream& out) {
  const config::Experiment exp =
      config::LoadExperiment(opts.experiment.ConfigPath(), opts.experiment.ToOverrides());
  const sim::ObsLayout layout = sim::ObsLayout::For(exp.env.kind);
  nlohmann::ordered_json j;
  j["env"] = std::string(sim::EnvName(exp.env.kind));
  j["world"] = exp.env.world;
  j["level"] = exp.level;
  j["stress"] = exp.stress.name;
  j["obs_dim"] = layout.dim();
  j["layout"] = layout.Describe();
  char hash[32];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(layout.Hash()));
  j["layout_hash"] = hash;
  auto segment = [](const char* name, int offset, int size) {
    return nlohmann::ordered_json{{"name", name}, {"offset", offset}, {"size", size}};
  };
  j["segments"] = nlohmann::ordered_json::array(
      {segment("pos", layout.pos_offset(), 2), segment("vel", layout.vel_offset(), 2),
       segment("extra", layout.extra_offset(), layout.extra_dim),
       segment("lidar", layout.lidar_offset(), sim::kLidarOut),
       segment("rgb", layout.rgb_offset(), sim::kRgbOut),
       segment("depth", layout.depth_offset(), sim::kDepthOut)});
  auto robots = nlohmann::ordered_json::array();
  for (int i = 0; i < sim::kNumRobots; ++i) {
    const sim::SensorSuite& s = exp.sensors[static_cast<std::size_t>(i)];
    nlohmann::ordered_json r;
    r["robot"] = "R" + std::to_string(i + 1);
    r["lidar"] = s.has_lidar ? nlohmann::ordered_json{{"range", s.lidar_range},
                                                      {"native_rays", s.lidar_rays}}
                             : nlohmann::ordered_json(nullptr);
    r["rgb"] = s.has_rgb;
    r["depth"] = s.has_depth;
    r["fov_deg"] = (s.has_rgb || s.has_depth) ? nlohmann::ordered_json(s.fov_deg)
                                              : nlohmann::ordered_json(nullptr);
    robots.push_back(r);
  }
  j["robots"] = robots;
  // the observation transform every adapting robot puts in front of the policy: phi's blocks
  const nn::Transform transform(layout.dim());
  auto blocks = nlohmann::ordered_json::array();
  for (const nn::Transform::Block& b : transform.blocks()) {
    blocks.push_back({{"name", b.name},
                      {"shape", b.cols == 1 ? nlohmann::ordered_json::array({b.rows})
                                            : nlohmann::ordered_json::array({b.rows, b.cols})},
                      {"offset", b.offset},
                      {"size", b.size()}});
  }
  j["transform"] = {{"num_params", transform.num_params()}, {"blocks", blocks}};
  j["stress_params"] = {{"noise_std", exp.stress.noise_std},
                        {"dropout_prob", exp.stress.dropout_prob},
                        {"delay_steps", exp.stress.delay_steps}};
  out << j.dump(2) << "\n";
  return 0;
}

}  // namespace

Subcommand RegisterDescribe(CLI::App& app) {
  auto opts = std::make_shared<DescribeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "describe",
      "print the observation layout, each robot's sensor suite and the transform's parameter "
      "blocks as JSON");
  AddExperimentFlags(*cmd, &opts->experiment, /*with_seed=*/false);
  return Bind(cmd, opts, &RunDescribe);
}

}  // namespace dcada::cli
