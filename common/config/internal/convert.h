#pragma once
// internal: dcada.schema messages <-> the plain domain structs (no validation here)

#include "common/config/method_params.h"
#include "common/schema/env_params.pb.h"
#include "common/schema/methods.pb.h"
#include "common/schema/sensors.pb.h"
#include "common/sim/params.h"

namespace dcada::config::internal {

// the common block and the block of kind; the other blocks stay zero
sim::EnvParams EnvFromProto(const schema::EnvParamsProto& proto, sim::EnvKind kind);
// the common block and the block of env.kind only
schema::EnvParamsProto EnvToProto(const sim::EnvParams& env);

sim::SensorSuite SuiteFromProto(const schema::SensorSuiteProto& proto);
schema::SensorSuiteProto SuiteToProto(const sim::SensorSuite& suite);

sim::StressParams StressFromProto(const schema::StressProto& proto);
// the magnitudes, without the name
schema::StressProto StressMagnitudesToProto(const sim::StressParams& stress);

// fields not set stay zero
MethodParams MethodFromProto(const schema::MethodConfig& proto);
// name, ablation and the fields the method uses
schema::MethodConfig MethodToProto(const MethodParams& params);

}  // namespace dcada::config::internal
