# the DDS kit of the three nodes (dcada::dds): entities, QoS from config, wire conversion, the
# node runner (one thread per node in a waitset, readers without listeners, stop signals), the
# node base and the common part of the nodes' main. The nodes themselves live beside their
# machines (sim_server/, robot_agent/, coordinator/); the kit links none of them.
add_library(dcada_dds dds_support.cc domain_config.cc wire.cc node_runner.cc sample_reader.cc
                      stop_signal.cc node_base.cc node_files.cc node_main.cc)
add_library(dcada::dds ALIAS dcada_dds)
target_link_libraries(dcada_dds
  PUBLIC dcada::dds_types dcada::config dcada::protocol dcada::security
  PRIVATE dcada::policy spdlog::spdlog CLI11::CLI11 nlohmann_json::nlohmann_json)
