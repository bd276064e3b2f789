# the coordinator state machine: schedule, budget, accept/reject; sees only rollout reports
add_library(dcada_coordinator_lib coordinator.cc)
add_library(dcada::coordinator_lib ALIAS dcada_coordinator_lib)
target_link_libraries(dcada_coordinator_lib PUBLIC dcada::core dcada::config dcada::protocol)

# the DDS executable (next to dcada in the build directory): the machine, its node, the kit,
# the result files and the policy's description (never the in-memory runtime)
add_executable(dcada_coordinator main.cc coordinator_node.cc)
target_link_libraries(dcada_coordinator
  PRIVATE dcada::coordinator_lib dcada::dds dcada::results dcada::policy spdlog::spdlog
          nlohmann_json::nlohmann_json)
set_target_properties(dcada_coordinator PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
