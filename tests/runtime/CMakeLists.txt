# tests for runtime
dcada_add_test(runtime_in_memory_bus_test LABEL unit SOURCES in_memory_bus_test.cc
               LIBS dcada::runtime)
dcada_add_test(runtime_batching_test LABEL integration SOURCES batching_test.cc
               LIBS dcada::runtime)
dcada_add_test(runtime_methods_test LABEL integration SOURCES methods_test.cc
               LIBS dcada::runtime)
dcada_add_test(runtime_run_experiment_test LABEL integration SOURCES run_experiment_test.cc
               LIBS dcada::runtime nlohmann_json::nlohmann_json Threads::Threads)
dcada_add_test(runtime_run_command_test LABEL integration SOURCES run_command_test.cc
               LIBS dcada::cli nlohmann_json::nlohmann_json)
# interposes malloc to count allocations; sanitizers interpose it themselves
if(NOT DCADA_SANITIZE)
  dcada_add_test(runtime_bus_alloc_test LABEL unit SOURCES bus_alloc_test.cc LIBS dcada::runtime)
endif()
dcada_add_test(runtime_resume_test LABEL integration SOURCES resume_test.cc
               LIBS dcada::runtime nlohmann_json::nlohmann_json)
