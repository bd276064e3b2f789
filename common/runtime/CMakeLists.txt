# the in-process runtime: the three state machines over an in-memory bus (dcada run); the result
# files are common/results
add_library(dcada_runtime in_memory_bus.cc in_process_run.cc run_experiment.cc)
add_library(dcada::runtime ALIAS dcada_runtime)
target_link_libraries(dcada_runtime
  PUBLIC dcada::sim_server_lib dcada::robot_agent_lib dcada::coordinator_lib dcada::config
         dcada::eval dcada::results)
