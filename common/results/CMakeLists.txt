# the result files of a run (dcada::results), below both runtimes: the in-process run and the
# coordinator's DDS node, and the run journal; dcada::security for SHA-256 only (the runs'
# config hash)
add_library(dcada_results results.cc journal.cc)
add_library(dcada::results ALIAS dcada_results)
target_link_libraries(dcada_results
  PUBLIC dcada::coordinator_lib dcada::config dcada::protocol
  PRIVATE dcada::eval dcada::security spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(dcada_results PRIVATE DCADA_PROTOBUF_VERSION="${Protobuf_VERSION}")
