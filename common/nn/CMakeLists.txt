add_library(dcada_nn policy.cc transform.cc mlp.cc tanh_gaussian.cc adam.cc)
add_library(dcada::nn ALIAS dcada_nn)
target_link_libraries(dcada_nn PUBLIC dcada::core Eigen3::Eigen)
