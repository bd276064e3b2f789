add_library(dcada_train a2c_trainer.cc chunk_pool.cc gae.cc model_selection.cc)
add_library(dcada::train ALIAS dcada_train)
target_link_libraries(dcada_train PUBLIC dcada::sim dcada::nn dcada::eval Threads::Threads)
