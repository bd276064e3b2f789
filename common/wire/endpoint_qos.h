#pragma once
// Every endpoint's QoS as its SEDP announcement gives it, with the DDS defaults filled in for
// the parameters the announcement omits (Cyclone omits those equal to the defaults), as JSON
// and as text in the manner of `ros2 topic info -v`.

#include <nlohmann/json.hpp>
#include <string>

#include "common/wire/analysis.h"

namespace dcada::wire {

/// The 12-byte GUID prefix and the entity id as dotted hex (Wireshark's spelling).
std::string GuidText(const Guid& g);

/// One endpoint: guid, participant, topic, type, kind, the QoS and `from_default` (the QoS
/// names whose value is the DDS default because the announcement omitted them).
nlohmann::ordered_json EndpointJson(const Endpoint& e);

/// Per topic: its type, writers and readers, and each endpoint's QoS.
std::string EndpointsText(const WireResult& r);

}  // namespace dcada::wire
