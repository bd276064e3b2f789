// dcada_robot_agent: one robot agent: its transform, its copy of the policy, its observations only
// (thin main: the node is robot_node.cc, the common main common/dds/node_main.cc)
#include "robot_agent/robot_node.h"

int main(int argc, char** argv) {
  return dcada::dds::NodeMain(argc, argv, dcada::dds::Role::kRobot, dcada::dds::RunRobotNode);
}
