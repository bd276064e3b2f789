# tests for the launcher of the distributed runtime (common/launch and dcada launch)
dcada_add_test(launch_supervisor_test LABEL unit TIMEOUT 120
               SOURCES supervisor_test.cc domain_test.cc plan_test.cc LIBS dcada::launch dcada::config)
# the dcada binary with stand-in scripts for the three DDS executables
dcada_add_test(launch_command_test LABEL integration TIMEOUT 240 SOURCES launch_command_test.cc
               LIBS dcada::launch dcada::config nlohmann_json::nlohmann_json)
add_dependencies(launch_command_test dcada)
