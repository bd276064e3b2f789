dcada_add_test(sim_sensors_test SOURCES sensors_test.cc LIBS dcada::sim)
dcada_add_test(sim_rewards_test SOURCES rewards_test.cc LIBS dcada::sim)
dcada_add_test(sim_world_test SOURCES world_test.cc LIBS dcada::sim dcada::config)
dcada_add_test(sim_paper_world_test SOURCES paper_world_test.cc LIBS dcada::sim dcada::config)
