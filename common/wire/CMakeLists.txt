# RTPS wire analysis of pcap captures and live capture (docs/WIRE.md), without CLI concerns
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCAP REQUIRED IMPORTED_TARGET libpcap)
add_library(dcada_wire rtps.cc packet.cc ipv4_reassembly.cc capture_file.cc live_capture.cc
                       analysis.cc endpoint_qos.cc validity.cc report.cc timeseries.cc aggregate.cc)
add_library(dcada::wire ALIAS dcada_wire)
target_link_libraries(dcada_wire PUBLIC dcada::core nlohmann_json::nlohmann_json
                                 PRIVATE PkgConfig::PCAP Threads::Threads)
