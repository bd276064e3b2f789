# the dcada executable run as a subprocess
dcada_add_test(cli_test LABEL integration SOURCES cli_test.cc LIBS dcada::config
               nlohmann_json::nlohmann_json)
add_dependencies(cli_test dcada)
