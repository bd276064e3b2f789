#pragma once
// The coordinator's DDS node (coordinator_node.cc), run by the main of dcada_coordinator.

#include "common/dds/node.h"

namespace dcada::dds {

/// Runs this process's node until the run is over and returns its counters; throws
/// std::runtime_error with a message for the user on any failure (after telling the others).
NodeCounters RunCoordinatorNode(const NodeOptions& options);

}  // namespace dcada::dds
