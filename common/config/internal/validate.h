#pragma once
// internal: range and consistency checks of config messages (through a Checker, so that every
// error names the file, line, field and the allowed values)

#include <string>

#include "common/config/internal/checker.h"
#include "common/sim/params.h"

namespace dcada::config::internal {

// a complete EnvParamsProto of kind: every field present, in range, circles inside the world,
// and no block of another environment
void ValidateEnv(const Checker& env, sim::EnvKind kind);

// one SensorSuiteProto (rays and range only with LiDAR)
void ValidateSuite(const Checker& robot);

// the magnitudes of a StressProto
void ValidateStress(const Checker& stress, Presence presence);

// the hyperparameters of a MethodConfig for method: no field the method does not use, each
// used field in range, and (complete) present
void ValidateMethodFields(const Checker& method, const std::string& name, bool complete);

// the three tables: names present and unique, entries complete
void ValidateLevelTable(const Checker& table);
void ValidateStressTable(const Checker& table);
void ValidateMethodTable(const Checker& table);

}  // namespace dcada::config::internal
