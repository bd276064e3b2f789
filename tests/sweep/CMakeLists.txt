# tests for sweeps and reports
dcada_add_test(sweep_plan_test LABEL unit SOURCES plan_test.cc LIBS dcada::sweep_lib)
dcada_add_test(sweep_stats_test LABEL unit SOURCES stats_test.cc LIBS dcada::sweep_lib)
dcada_add_test(sweep_report_test LABEL unit SOURCES report_test.cc
               LIBS dcada::cli nlohmann_json::nlohmann_json)
dcada_add_test(sweep_command_test LABEL integration SOURCES sweep_test.cc
               LIBS dcada::cli nlohmann_json::nlohmann_json)
dcada_add_test(sweep_report_figures_test LABEL integration SOURCES report_figures_test.cc
               LIBS dcada::cli nlohmann_json::nlohmann_json)
dcada_add_test(sweep_qos_files_test LABEL unit SOURCES qos_sweep_files_test.cc
               LIBS dcada::sweep_lib)
