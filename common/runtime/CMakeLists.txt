# the in-process runtime: the three state machines over an in-memory bus, and the result files
add_library(dcada_runtime in_memory_bus.cc in_process_run.cc run_experiment.cc results.cc)
add_library(dcada::runtime ALIAS dcada_runtime)
target_link_libraries(dcada_runtime
  PUBLIC dcada::sim_server_lib dcada::robot_agent_lib dcada::coordinator_lib dcada::config
         dcada::eval
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(dcada_runtime PRIVATE DCADA_PROTOBUF_VERSION="${Protobuf_VERSION}")
