// dcada_sim_server: the simulator server: steps the world for the robots of a distributed run
// (thin main: everything is in common/dds)
#include "common/dds/node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kSimulator);
}
