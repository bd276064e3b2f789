#pragma once
// internal: the embedded configs, parsed and validated once per process

#include <string>
#include <string_view>

#include "common/config/internal/locator.h"
#include "common/config/internal/text_source.h"
#include "common/schema/env_params.pb.h"
#include "common/schema/experiment.pb.h"
#include "common/schema/methods.pb.h"
#include "common/schema/sensors.pb.h"
#include "common/sim/params.h"

namespace dcada::config::internal {

inline constexpr std::string_view kLevelsPath = "configs/heterogeneity.pbtxt";
inline constexpr std::string_view kStressPath = "configs/stress.pbtxt";
inline constexpr std::string_view kMethodsPath = "configs/methods.pbtxt";
inline constexpr std::string_view kDefaultExperimentPath = "configs/experiments/default.pbtxt";

// "<root>/" for the default world, "<root>/<world>/" for another (configs/envs, checkpoints)
std::string WorldDir(std::string_view root, std::string_view world);

// "configs/envs/<env>.pbtxt" for the default world, "configs/envs/<world>/<env>.pbtxt" else
std::string EnvPath(sim::EnvKind kind, std::string_view world = "default");

// a world preset's file of an environment (world: one of config::WorldNames())
const Parsed<schema::EnvParamsProto>& EnvFile(sim::EnvKind kind,
                                              std::string_view world = "default");
const Parsed<schema::HeterogeneityTable>& LevelTable();
const Parsed<schema::StressTable>& StressTable();
const Parsed<schema::MethodTable>& MethodTable();
// parsed only: it is validated as part of every experiment
const Parsed<schema::ExperimentConfig>& DefaultExperiment();

// a complete environment file, checked on its own
void ValidateEnvFile(const Parsed<schema::EnvParamsProto>& file, sim::EnvKind kind);

template <class M>
Layer RootLayer(const Parsed<M>& parsed) {
  return Layer{parsed.source, &parsed.message, parsed.tree.get(), "", false};
}

// index of the entry called name in a repeated message field with a name, or -1
template <class Repeated>
int FindByName(const Repeated& entries, std::string_view name) {
  for (int i = 0; i < entries.size(); ++i) {
    if (entries.Get(i).name() == name) return i;
  }
  return -1;
}

}  // namespace dcada::config::internal
