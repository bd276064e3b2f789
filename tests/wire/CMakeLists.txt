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

# classic pcap files and IPv4 fragmentation for the reassembly tests (and dcada_wire_fragment)
add_library(dcada_wire_test_support STATIC pcap_fragmenter.cc)
target_include_directories(dcada_wire_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dcada_wire_test_support PUBLIC dcada::options)
add_executable(dcada_wire_fragment fragment_tool.cc)
target_link_libraries(dcada_wire_fragment PRIVATE dcada_wire_test_support)
dcada_add_test(wire_reassembly_test SOURCES reassembly_test.cc
               LIBS dcada::wire dcada_wire_test_support)
dcada_add_test(wire_fragment_fixture_test SOURCES fragment_fixture_test.cc
               LIBS dcada::wire dcada_wire_test_support)
# dcada wire against Wireshark's RTPS dissector on the fixture and its fragmented copy
dcada_add_test(wire_tshark_test SOURCES tshark_test.cc
               LIBS dcada::wire dcada_wire_test_support)
# a live capture on lo: destination-port filter, statistics sidecar (root; skipped without)
dcada_add_test(wire_live_capture_test LABEL integration SOURCES live_capture_test.cc
               LIBS dcada::wire)
# two network namespaces joined by a veth pair: direction-out captures merge to every datagram
# once (root; skipped without)
add_test(NAME wire_netns_direction_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_direction_test.sh
                 $<TARGET_FILE:dcada_wire_capture> $<TARGET_FILE:dcada>)
set_tests_properties(wire_netns_direction_test PROPERTIES LABELS integration TIMEOUT 60
                     SKIP_RETURN_CODE 77)
dcada_add_test(wire_aggregate_test SOURCES aggregate_test.cc LIBS dcada::wire)
