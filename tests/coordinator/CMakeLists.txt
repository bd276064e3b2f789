# tests for coordinator
dcada_add_test(coordinator_test LABEL unit SOURCES coordinator_test.cc
               LIBS dcada::coordinator_lib)
dcada_add_test(coordinator_interface_test LABEL unit SOURCES coordinator_interface_test.cc
               LIBS dcada::coordinator_lib Eigen3::Eigen)
