dcada_add_test(security_pki_test SOURCES pki_test.cc LIBS dcada::security)

# a hostile participant built against the project's IDL (docs/SECURITY.md §Tests)
add_executable(dcada_rogue rogue.cc)
target_link_libraries(dcada_rogue PRIVATE dcada::dds dcada::security dcada::config CLI11::CLI11
                                          nlohmann_json::nlohmann_json dcada::options)
# secured runs with the rogue in their domain, real processes on loopback
dcada_add_test(security_rogue_test LABEL security TIMEOUT 600 SOURCES rogue_test.cc
               LIBS dcada::launch nlohmann_json::nlohmann_json)
target_compile_definitions(security_rogue_test PRIVATE DCADA_ROGUE="$<TARGET_FILE:dcada_rogue>")
add_dependencies(security_rogue_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator
                 dcada_rogue)
