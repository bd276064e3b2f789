dcada_add_test(core_rng_test SOURCES rng_test.cc LIBS dcada::core)
dcada_add_test(core_atomic_file_test SOURCES atomic_file_test.cc LIBS dcada::core)
