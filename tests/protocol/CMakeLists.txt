# tests for protocol
dcada_add_test(protocol_messages_test LABEL unit SOURCES messages_test.cc LIBS dcada::protocol)
