// dcada_sim_server: the simulator server: steps the world for the robots of a distributed run
// (thin main: the node is sim_node.cc, the common main common/dds/node_main.cc)
#include "sim_server/sim_node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kSimulator, dcada::dds::RunSimNode);
}
