# the robot agent state machine: own observation -> own action, reacts to team messages
add_library(dcada_robot_agent_lib robot_agent.cc obs_normalizer.cc local_fine_tuner.cc)
add_library(dcada::robot_agent_lib ALIAS dcada_robot_agent_lib)
target_link_libraries(dcada_robot_agent_lib PUBLIC dcada::nn dcada::config dcada::protocol)
