# tests for sim_server
dcada_add_test(sim_server_test LABEL unit SOURCES sim_server_test.cc
               LIBS dcada::sim_server_lib dcada::config dcada::eval dcada::results)
dcada_add_test(step_deadline_test LABEL unit SOURCES step_deadline_test.cc
               LIBS dcada::sim_server_lib dcada::config)
