# the robot agent state machine: own observation -> own action, reacts to team messages
add_library(dcada_robot_agent_lib robot_agent.cc obs_normalizer.cc local_fine_tuner.cc)
add_library(dcada::robot_agent_lib ALIAS dcada_robot_agent_lib)
target_link_libraries(dcada_robot_agent_lib PUBLIC dcada::nn dcada::config dcada::protocol)

# the DDS executable (next to dcada in the build directory): the machine, its node, the kit
add_executable(dcada_robot_agent main.cc robot_node.cc)
target_link_libraries(dcada_robot_agent
  PRIVATE dcada::robot_agent_lib dcada::dds dcada::policy spdlog::spdlog)
set_target_properties(dcada_robot_agent PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
