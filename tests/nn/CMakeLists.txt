# tests for nn
dcada_add_test(nn_policy_test LABEL unit SOURCES policy_test.cc LIBS dcada::nn)
dcada_add_test(nn_transform_test LABEL unit SOURCES transform_test.cc LIBS dcada::nn)
# interposes malloc to count allocations; sanitizers interpose it themselves
if(NOT DCADA_SANITIZE)
  dcada_add_test(nn_alloc_test LABEL unit SOURCES alloc_test.cc LIBS dcada::nn)
endif()
