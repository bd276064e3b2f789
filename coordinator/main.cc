// dcada_coordinator: the coordinator: schedule, budget, accept/reject from scalar returns
// (thin main: the node is coordinator_node.cc, the common main common/dds/node_main.cc)
#include "coordinator/coordinator_node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kCoordinator,
                              dcada::dds::RunCoordinatorNode);
}
