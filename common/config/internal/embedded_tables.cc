#include "common/config/internal/embedded_tables.h"

#include <map>
#include <mutex>

#include "common/config/internal/checker.h"
#include "common/config/internal/validate.h"

namespace dcada::config::internal {
namespace {

Parsed<schema::EnvParamsProto> LoadEnvFile(sim::EnvKind kind, std::string_view world) {
  auto file = ParseEmbedded<schema::EnvParamsProto>(EnvPath(kind, world));
  ValidateEnvFile(file, kind);
  return file;
}

// parses an embedded table and checks it with validate(checker)
template <class M, class Validate>
Parsed<M> LoadTable(std::string_view path, Validate validate) {
  auto table = ParseEmbedded<M>(path);
  const Locator locator(RootLayer(table));
  validate(Checker(locator, table.message));
  return table;
}

}  // namespace

std::string WorldDir(std::string_view root, std::string_view world) {
  std::string dir(root);
  dir.append("/");
  if (world != "default") dir.append(world).append("/");
  return dir;
}

std::string EnvPath(sim::EnvKind kind, std::string_view world) {
  return WorldDir("configs/envs", world) + std::string(sim::EnvName(kind)) + ".pbtxt";
}

void ValidateEnvFile(const Parsed<schema::EnvParamsProto>& file, sim::EnvKind kind) {
  const Locator locator(RootLayer(file));
  ValidateEnv(Checker(locator, file.message), kind);
}

const Parsed<schema::EnvParamsProto>& EnvFile(sim::EnvKind kind, std::string_view world) {
  // parsed and validated once per process; the map's nodes never move
  static std::mutex mutex;
  static std::map<std::string, Parsed<schema::EnvParamsProto>> files;
  const std::string key = EnvPath(kind, world);
  const std::lock_guard lock(mutex);
  auto it = files.find(key);
  if (it == files.end()) it = files.emplace(key, LoadEnvFile(kind, world)).first;
  return it->second;
}

const Parsed<schema::HeterogeneityTable>& LevelTable() {
  static const auto table = LoadTable<schema::HeterogeneityTable>(kLevelsPath, ValidateLevelTable);
  return table;
}

const Parsed<schema::StressTable>& StressTable() {
  static const auto table = LoadTable<schema::StressTable>(kStressPath, ValidateStressTable);
  return table;
}

const Parsed<schema::MethodTable>& MethodTable() {
  static const auto table = LoadTable<schema::MethodTable>(kMethodsPath, ValidateMethodTable);
  return table;
}

const Parsed<schema::ExperimentConfig>& DefaultExperiment() {
  static const auto file = ParseEmbedded<schema::ExperimentConfig>(kDefaultExperimentPath);
  return file;
}

}  // namespace dcada::config::internal
