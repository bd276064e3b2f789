add_library(dcada_core rng.cc atomic_file.cc)
add_library(dcada::core ALIAS dcada_core)
target_include_directories(dcada_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dcada_core PUBLIC dcada::options)
