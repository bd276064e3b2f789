dcada_add_test(security_pki_test SOURCES pki_test.cc LIBS dcada::security)
