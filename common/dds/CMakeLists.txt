# the DDS edges of the three state machines (dcada::dds): wire conversion, QoS, the three nodes
# and the shared main of their executables
add_library(dcada_dds dds_support.cc wire.cc node_base.cc sim_node.cc robot_node.cc
                      coordinator_node.cc node_main.cc)
add_library(dcada::dds ALIAS dcada_dds)
target_link_libraries(dcada_dds
  PUBLIC dcada::dds_types dcada::config dcada::protocol
  PRIVATE dcada::sim_server_lib dcada::robot_agent_lib dcada::coordinator_lib dcada::runtime
          dcada::cli spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)
