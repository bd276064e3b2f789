dcada_add_test(wire_rtps_test SOURCES rtps_test.cc LIBS dcada::wire)
dcada_add_test(wire_fixture_test SOURCES fixture_test.cc LIBS dcada::wire)

# records one domain's RTPS traffic on lo (regenerates fixtures/small_run.pcap; README.md)
add_executable(dcada_wire_capture capture_tool.cc)
target_link_libraries(dcada_wire_capture PRIVATE dcada::wire)
dcada_add_test(wire_command_test SOURCES wire_command_test.cc LIBS dcada::cli)
# a live capture of a real distributed run (root or CAP_NET_RAW; skipped without)
dcada_add_test(wire_capture_launch_test LABEL integration TIMEOUT 180
               SOURCES capture_launch_test.cc LIBS dcada::wire nlohmann_json::nlohmann_json)
add_dependencies(wire_capture_launch_test dcada dcada_sim_server dcada_robot_agent
                 dcada_coordinator)
# `dcada qos-sweep` of three transport variants over real processes (capture when permitted)
dcada_add_test(wire_qos_sweep_test LABEL integration TIMEOUT 300
               SOURCES qos_sweep_test.cc LIBS dcada::wire nlohmann_json::nlohmann_json)
add_dependencies(wire_qos_sweep_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
