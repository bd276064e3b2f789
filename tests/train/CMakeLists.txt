dcada_add_test(train_gae_test SOURCES gae_test.cc LIBS dcada::train)
dcada_add_test(train_a2c_test LABEL integration TIMEOUT 300 SOURCES a2c_test.cc
               LIBS dcada::train dcada::config dcada::eval)
dcada_add_test(train_model_selection_test LABEL integration TIMEOUT 300
               SOURCES model_selection_test.cc LIBS dcada::train dcada::config)
