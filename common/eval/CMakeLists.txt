add_library(dcada_eval controller.cc episode.cc summary.cc)
add_library(dcada::eval ALIAS dcada_eval)
target_link_libraries(dcada_eval PUBLIC dcada::sim dcada::nn)
