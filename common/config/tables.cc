#include "common/config/tables.h"

#include "common/config/config_error.h"
#include "common/config/internal/checker.h"
#include "common/config/internal/convert.h"
#include "common/config/internal/embedded_tables.h"

namespace dcada::config {
namespace {

using internal::FindByName;

template <class Repeated>
std::vector<std::string> NamesOf(const Repeated& entries) {
  std::vector<std::string> names;
  for (const auto& entry : entries) names.push_back(entry.name());
  return names;
}

[[noreturn]] void Unknown(std::string_view what, std::string_view name,
                          const std::vector<std::string>& allowed) {
  throw ConfigError("unknown " + std::string(what) + " '" + std::string(name) +
                    "'; allowed: " + internal::JoinNames(allowed));
}

}  // namespace

std::vector<std::string> WorldNames() { return {"default", "paper"}; }

sim::EnvParams LoadEnvParams(sim::EnvKind kind, std::string_view world) {
  const std::vector<std::string> worlds = WorldNames();
  if (std::find(worlds.begin(), worlds.end(), world) == worlds.end()) {
    Unknown("world", world, worlds);
  }
  sim::EnvParams env = internal::EnvFromProto(internal::EnvFile(kind, world).message, kind);
  env.world = std::string(world);
  return env;
}

std::string ShippedCheckpoint(sim::EnvKind kind, std::string_view world) {
  return internal::WorldDir("checkpoints", world) + std::string(sim::EnvName(kind)) + ".pb";
}

sim::EnvParams LoadEnvParamsFile(const std::filesystem::path& file, sim::EnvKind kind) {
  const auto parsed = internal::ParseFile<schema::EnvParamsProto>(file);
  internal::ValidateEnvFile(parsed, kind);
  return internal::EnvFromProto(parsed.message, kind);
}

sim::TeamSensors LoadLevel(std::string_view level) {
  const auto& levels = internal::LevelTable().message.level();
  const int index = FindByName(levels, level);
  if (index < 0) Unknown("level", level, LevelNames());
  sim::TeamSensors sensors;
  for (int r = 0; r < sim::kNumRobots; ++r) {
    sensors[static_cast<std::size_t>(r)] = internal::SuiteFromProto(levels.Get(index).robot(r));
  }
  return sensors;
}

sim::StressParams LoadStress(std::string_view name) {
  const auto& conditions = internal::StressTable().message.stress();
  const int index = FindByName(conditions, name);
  if (index < 0) Unknown("stress condition", name, StressNames());
  return internal::StressFromProto(conditions.Get(index));
}

MethodParams LoadMethod(std::string_view method, std::string_view ablation) {
  const auto& table = internal::MethodTable().message;
  const int m = FindByName(table.method(), method);
  if (m < 0) Unknown("method", method, MethodNames());
  const int a = FindByName(table.ablation(), ablation);
  if (a < 0) Unknown("ablation", ablation, AblationNames());
  const schema::Ablation& entry = table.ablation(a);
  if (entry.has_method() && entry.method() != method) {
    throw ConfigError("ablation '" + std::string(ablation) + "' applies to method '" +
                      entry.method() + "', not '" + std::string(method) + "'");
  }
  schema::MethodConfig merged = table.method(m);
  internal::OverrideMerge(entry.overrides(), &merged);
  merged.set_ablation(std::string(ablation));
  return internal::MethodFromProto(merged);
}

std::vector<std::string> EnvNames() {
  std::vector<std::string> names;
  for (const auto kind :
       {sim::EnvKind::kWarehouse, sim::EnvKind::kSearchRescue, sim::EnvKind::kMapping}) {
    names.emplace_back(sim::EnvName(kind));
  }
  return names;
}

std::vector<std::string> LevelNames() { return NamesOf(internal::LevelTable().message.level()); }

std::vector<std::string> StressNames() { return NamesOf(internal::StressTable().message.stress()); }

std::vector<std::string> MethodNames() { return NamesOf(internal::MethodTable().message.method()); }

std::vector<std::string> AblationNames() {
  return NamesOf(internal::MethodTable().message.ablation());
}

}  // namespace dcada::config
