# the plain message structs shared by the sim server, the robot agents and the coordinator
add_library(dcada_protocol INTERFACE)
add_library(dcada::protocol ALIAS dcada_protocol)
target_link_libraries(dcada_protocol INTERFACE dcada::core)
