#pragma once
// internal: the transport section of an experiment, checked and converted

#include <filesystem>

#include "common/config/internal/checker.h"
#include "common/config/transport.h"
#include "common/schema/transport.pb.h"

namespace dcada::config::internal {

// every field of a merged TransportConfig (checked by c) present and valid; the QoS names
// resolved (qos_file relative to base_dir: the experiment file's directory)
TransportParams ResolveTransport(const Checker& c, const std::filesystem::path& base_dir);

// the Cyclone DDS fields (profile, interface, peers, multicast, max_message_size) of the
// TransportConfig checked by c, into t (cyclone_fields.cc)
void ResolveCyclone(const Checker& c, TransportParams* t);
void CycloneToProto(const TransportParams& t, schema::TransportConfig* p);

// the names and values (profiles by name), so that resolving it again gives the same params
schema::TransportConfig TransportToProto(const TransportParams& t);

}  // namespace dcada::config::internal
