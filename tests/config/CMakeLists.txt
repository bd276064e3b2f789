# tests for config: embedded tables, experiment resolution, error messages, checkpoints
dcada_add_test(config_tables_test LABEL unit SOURCES tables_test.cc LIBS dcada::config)
dcada_add_test(config_experiment_test LABEL unit SOURCES experiment_test.cc LIBS dcada::config)
dcada_add_test(config_errors_test LABEL unit SOURCES errors_test.cc LIBS dcada::config)
dcada_add_test(config_checkpoint_test LABEL unit SOURCES checkpoint_test.cc LIBS dcada::config)
dcada_add_test(config_transport_test LABEL unit SOURCES transport_test.cc cyclone_transport_test.cc
               LIBS dcada::config)
