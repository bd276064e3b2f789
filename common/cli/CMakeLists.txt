add_library(dcada_cli experiment_flags.cc flag_checks.cc describe_command.cc rollout_command.cc
                      pretrain_command.cc policy_source.cc run_command.cc
                      sweep_command.cc report_command.cc launch_command.cc
                      wire_command.cc qos_sweep_command.cc security_command.cc checkpoint_command.cc
                      top_command.cc
                      plot_script.cc)
add_library(dcada::cli ALIAS dcada_cli)
target_link_libraries(dcada_cli PUBLIC dcada::config dcada::eval dcada::train CLI11::CLI11 spdlog::spdlog
                                       nlohmann_json::nlohmann_json dcada::runtime
                                       dcada::sweep_lib dcada::launch dcada::wire
                                       dcada::policy dcada::security dcada::protocol)
target_compile_definitions(dcada_cli PRIVATE DCADA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dcada dcada_main.cc)
target_link_libraries(dcada PRIVATE dcada::cli)
set_target_properties(dcada PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
