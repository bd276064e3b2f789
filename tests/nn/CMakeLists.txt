# tests for nn
dcada_add_test(nn_policy_test LABEL unit SOURCES policy_test.cc LIBS dcada::nn)
dcada_add_test(nn_transform_test LABEL unit SOURCES transform_test.cc LIBS dcada::nn)
# interposes malloc to count allocations; sanitizers interpose it themselves
if(NOT DCADA_SANITIZE)
  dcada_add_test(nn_alloc_test LABEL unit SOURCES alloc_test.cc LIBS dcada::nn)
endif()
dcada_add_test(nn_mlp_test LABEL unit SOURCES mlp_test.cc LIBS dcada::nn)
dcada_add_test(nn_tanh_gaussian_test LABEL unit SOURCES tanh_gaussian_test.cc LIBS dcada::nn)
dcada_add_test(nn_adam_test LABEL unit SOURCES adam_test.cc LIBS dcada::nn)
dcada_add_test(nn_transform_backward_test LABEL unit SOURCES transform_backward_test.cc LIBS dcada::nn)
dcada_add_test(nn_policy_batch_test LABEL unit SOURCES policy_batch_test.cc LIBS dcada::nn)
