# supervision of the distributed runtime's processes (dcada launch), without CLI concerns
add_library(dcada_launch supervisor.cc supervise.cc domain.cc file_lock.cc run_dir.cc log_tail.cc stop_signals.cc plan.cc)
add_library(dcada::launch ALIAS dcada_launch)
target_link_libraries(dcada_launch PUBLIC dcada::core PRIVATE dcada::config dcada::protocol dcada::schema)
