// dcada_robot_agent: one robot agent: its transform, its copy of the policy, its observations only
// (thin main: everything is in common/dds)
#include "common/dds/node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kRobot);
}
