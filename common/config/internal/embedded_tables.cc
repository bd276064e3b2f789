#include "common/config/internal/embedded_tables.h"

#include "common/config/internal/checker.h"
#include "common/config/internal/validate.h"

namespace dcada::config::internal {
namespace {

Parsed<schema::EnvParamsProto> LoadEnvFile(sim::EnvKind kind) {
  auto file = ParseEmbedded<schema::EnvParamsProto>(EnvPath(kind));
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

std::string EnvPath(sim::EnvKind kind) {
  return "configs/envs/" + std::string(sim::EnvName(kind)) + ".pbtxt";
}

void ValidateEnvFile(const Parsed<schema::EnvParamsProto>& file, sim::EnvKind kind) {
  const Locator locator(RootLayer(file));
  ValidateEnv(Checker(locator, file.message), kind);
}

const Parsed<schema::EnvParamsProto>& EnvFile(sim::EnvKind kind) {
  switch (kind) {
    case sim::EnvKind::kWarehouse: {
      static const auto file = LoadEnvFile(kind);
      return file;
    }
    case sim::EnvKind::kSearchRescue: {
      static const auto file = LoadEnvFile(kind);
      return file;
    }
    case sim::EnvKind::kMapping:
      break;
  }
  static const auto file = LoadEnvFile(sim::EnvKind::kMapping);
  return file;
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
