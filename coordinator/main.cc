// dcada_coordinator: the coordinator: schedule, budget, accept/reject from scalar returns
// (thin main: everything is in common/dds)
#include "common/dds/node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kCoordinator);
}
