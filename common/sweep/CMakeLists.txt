# sweeps and reports: plans (the only protobuf user here is plan_loader.cc), the threaded
# runner over runtime::RunExperiment, summary records, statistics and the report tables
add_library(dcada_sweep_lib plan.cc plan_loader.cc progress.cc runner.cc run_record.cc stats.cc
                            qos_plan_loader.cc qos_table.cc
                            report.cc report_levels.cc
                            report_suites.cc internal/report_groups.cc)
add_library(dcada::sweep_lib ALIAS dcada_sweep_lib)
target_link_libraries(dcada_sweep_lib
  PUBLIC dcada::runtime dcada::config
  PRIVATE dcada::schema nlohmann_json::nlohmann_json Threads::Threads)
