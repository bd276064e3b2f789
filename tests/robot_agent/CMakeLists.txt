# tests for robot_agent
dcada_add_test(robot_agent_test LABEL unit SOURCES robot_agent_test.cc LIBS dcada::robot_agent_lib)
dcada_add_test(robot_local_fine_tuner_test LABEL unit SOURCES local_fine_tuner_test.cc
               LIBS dcada::robot_agent_lib)
dcada_add_test(robot_obs_normalizer_test LABEL unit SOURCES obs_normalizer_test.cc
               LIBS dcada::robot_agent_lib)
