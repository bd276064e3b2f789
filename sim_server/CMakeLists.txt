# the simulator server state machine: owns the world, steps it with the robots' actions
add_library(dcada_sim_server_lib sim_server.cc)
add_library(dcada::sim_server_lib ALIAS dcada_sim_server_lib)
target_link_libraries(dcada_sim_server_lib PUBLIC dcada::sim dcada::protocol)
