#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/config/method_params.h"
#include "common/sim/params.h"

namespace dcada::config {

/// The world presets, in order: "default" (configs/envs/<env>.pbtxt) and "paper"
/// (configs/envs/paper/<env>.pbtxt, the published worlds; docs/SIMULATOR.md §World presets).
std::vector<std::string> WorldNames();

/// The shipped world parameters of one environment in a preset (embedded), validated, with
/// `world` set. Only `common` and the block of `kind` are filled; the other blocks stay zero.
/// Throws ConfigError for an unknown preset ("unknown world 'x'; allowed: default, paper").
sim::EnvParams LoadEnvParams(sim::EnvKind kind, std::string_view world = "default");

/// Where a preset's shipped checkpoint of an environment lives: checkpoints/<env>.pb for the
/// default world, checkpoints/<world>/<env>.pb for another.
std::string ShippedCheckpoint(sim::EnvKind kind, std::string_view world);

/// The same from a complete environment file on disk (every field required); throws
/// ConfigError naming the file, line and field on any problem.
sim::EnvParams LoadEnvParamsFile(const std::filesystem::path& file, sim::EnvKind kind);

/// The four sensor suites of a heterogeneity level (configs/heterogeneity.pbtxt).
/// Throws ConfigError "unknown level 'H9'; allowed: H0, H1, H2, H3".
sim::TeamSensors LoadLevel(std::string_view level);

/// An observation-stress condition (configs/stress.pbtxt); throws ConfigError when unknown.
sim::StressParams LoadStress(std::string_view name);

/// A method's hyperparameters (configs/methods.pbtxt) with an ablation applied ("none" for
/// none); throws ConfigError when either is unknown or the ablation is of another method.
MethodParams LoadMethod(std::string_view method, std::string_view ablation = "none");

/// Names in the order of their tables, for command-line help and error messages.
std::vector<std::string> EnvNames();
std::vector<std::string> LevelNames();
std::vector<std::string> StressNames();
std::vector<std::string> MethodNames();
std::vector<std::string> AblationNames();

}  // namespace dcada::config
