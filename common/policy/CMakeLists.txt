# policy and checkpoint resolution, shared by the dcada tool and the robot and coordinator nodes
add_library(dcada_policy policy_source.cc)
add_library(dcada::policy ALIAS dcada_policy)
target_link_libraries(dcada_policy PUBLIC dcada::config dcada::nn PRIVATE spdlog::spdlog)
target_compile_definitions(dcada_policy PRIVATE DCADA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
