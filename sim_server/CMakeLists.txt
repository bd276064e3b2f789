# the simulator server state machine: owns the world, steps it with the robots' actions
add_library(dcada_sim_server_lib sim_server.cc)
add_library(dcada::sim_server_lib ALIAS dcada_sim_server_lib)
target_link_libraries(dcada_sim_server_lib PUBLIC dcada::sim dcada::protocol)

# the DDS executable (next to dcada in the build directory): the machine, its node, the kit
add_executable(dcada_sim_server main.cc sim_node.cc)
target_link_libraries(dcada_sim_server PRIVATE dcada::sim_server_lib dcada::dds spdlog::spdlog)
set_target_properties(dcada_sim_server PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
