#pragma once
// internal: the hyperparameter fields of dcada.schema.MethodConfig, their ranges, the
// MethodParams member each fills, and which fields each method uses

#include <string>
#include <string_view>
#include <vector>

#include "common/config/internal/checker.h"
#include "common/config/method_params.h"

namespace dcada::config::internal {

enum class FieldType { kInt, kReal, kBool };

struct MethodField {
  std::string_view name;
  FieldType type = FieldType::kReal;
  int MethodParams::*int_member = nullptr;
  double MethodParams::*real_member = nullptr;
  bool MethodParams::*bool_member = nullptr;
  IntRange int_range;
  RealRange real_range;
};

// every hyperparameter field, in the order of methods.proto
const std::vector<MethodField>& MethodFields();

// the names of the methods the code implements (config::Method), in the order of docs/METHODS.md
// §Hyperparameters
const std::vector<std::string>& KnownMethods();

// the fields a method uses (all of them must be set in its table entry, no others)
const std::vector<std::string_view>& UsedFields(Method method);

// the method of a name already checked against KnownMethods() (std::logic_error otherwise)
Method CheckedMethod(std::string_view name);

}  // namespace dcada::config::internal
