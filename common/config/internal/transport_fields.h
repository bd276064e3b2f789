#pragma once
// internal: the transport section of an experiment, checked and converted

#include "common/config/internal/checker.h"
#include "common/config/transport.h"
#include "common/schema/transport.pb.h"

namespace dcada::config::internal {

// every field of a merged TransportConfig (checked by c) present and valid; the QoS names
// resolved
TransportParams ResolveTransport(const Checker& c);

// the names and values (profiles by name), so that resolving it again gives the same params
schema::TransportConfig TransportToProto(const TransportParams& t);

}  // namespace dcada::config::internal
