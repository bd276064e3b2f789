# committed fingerprints of a few runs: results must not change unless a change says so
dcada_add_test(fingerprint_test LABEL integration TIMEOUT 600 SOURCES fingerprint_test.cc
               LIBS nlohmann_json::nlohmann_json)
add_dependencies(fingerprint_test dcada dcada_sim_server dcada_robot_agent dcada_coordinator)
