dcada_add_test(core_rng_test SOURCES rng_test.cc LIBS dcada::core)
